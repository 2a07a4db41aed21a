// hostsim/options.cpp - command-line parsing with getopt_long (see options.h).
#include "options.h"

#include <getopt.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <sstream>

namespace hostsim {

void print_usage(FILE *f)
{
    std::fprintf(f,
                 "usage: hostsim [options]\n"
                 "ODE host simulator of the HRC cell: Panda from URDF, table, trace-driven mannequin.\n"
                 "Publishes PANDA_STATUS (every step), HUMAN_SKELETON (skeleton rate), SIM_TRUTH (every step);\n"
                 "executes PANDA_COMMAND. Lockstep: step k runs when the PANDA_COMMAND with utime ==\n"
                 "PANDA_STATUS(k).utime (= k * period in us) has arrived.\n\n"
                 "  --urdf FILE           robot URDF (default data/panda.urdf)\n"
                 "  --trace FILE          skeleton trace CSV (docs/DESIGN.md §8); default: no person\n"
                 "  --cell FILE           cell layout JSON (default: built-in, = data/cell.json)\n"
                 "  --phase-offset S      trace time at simulation time 0 [s] (default 0)\n"
                 "  --duration S          simulated time to run [s]; 0 = until SIGINT/SIGTERM (default 0)\n"
                 "  --period S            physics period [s], whole microseconds in (0, 0.1] (default 0.001)\n"
                 "  --lockstep            step only on the matching command (default; deterministic)\n"
                 "  --free-run            real-time pacing; a command older than 0.1 s holds position\n"
                 "  --control-mode M      position (default) or velocity\n"
                 "  --skeleton-rate HZ    HUMAN_SKELETON capture rate (0, 1000] (default 30)\n"
                 "  --jitter S            max extra skeleton delay [s] in [0, 1) (default 0)\n"
                 "  --dropout P           skeleton loss probability in [0, 1] (default 0)\n"
                 "  --seed N              seed for jitter and dropouts (default 1)\n"
                 "  --q0 Q1,...,Q7        initial joint positions [rad] (default 0,-0.3,0,-2.2,0,2.0,0.7854)\n"
                 "  --source-id N         HUMAN_SKELETON source_id (default 1 = SOURCE_HOSTSIM)\n"
                 "  --cell-id N           HUMAN_SKELETON cell_id: the cell it is addressed to (default 1)\n"
                 "  --key FILE            the cell's key (64 hex digits, mode 600): sign every\n"
                 "                        HUMAN_SKELETON with HMAC-SHA256 (default: unsigned)\n"
                 "  --timeout S           lockstep: wall time to wait for a command (default 2)\n"
                 "  --start-timeout S     lockstep: wall time to wait for the first command (default 10)\n"
                 "  --lcm-url URL         LCM provider, e.g. udpm://239.255.76.67:7667?ttl=0 (default: LCM's)\n"
                 "  --help                this text\n"
                 "A value follows its option or an '=' (--period=0.002); options are spelled out in full.\n"
                 "Exit status: 0 done (duration reached or signal), 1 runtime error (e.g. lockstep timeout),\n"
                 "2 bad option or input file.\n");
}

namespace {

bool to_double(const std::string &s, double *v)
{
    errno = 0;
    char *end = nullptr;
    const double x = std::strtod(s.c_str(), &end);
    if (s.empty() || end == s.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(x)) {
        return false;
    }
    *v = x;
    return true;
}

bool to_u64(const std::string &s, uint64_t *v)
{
    errno = 0;
    char *end = nullptr;
    if (s.empty() || s[0] == '-') {
        return false;
    }
    const unsigned long long x = std::strtoull(s.c_str(), &end, 10);
    if (*end != '\0' || errno == ERANGE) {
        return false;
    }
    *v = x;
    return true;
}

// A number option with its accepted range [lo, hi] (lo_open: lo itself refused).
bool number(const std::string &opt, const std::string &val, double lo, bool lo_open, double hi, bool hi_open,
            double *out, std::string *err)
{
    double v = 0.0;
    if (!to_double(val, &v) || v < lo || (lo_open && v == lo) || v > hi || (hi_open && v == hi)) {
        std::ostringstream os;
        os << opt << ": expected a number in " << (lo_open ? "(" : "[") << lo << ", " << hi << (hi_open ? ")" : "]")
           << ", got '" << val << "'";
        *err = os.str();
        return false;
    }
    *out = v;
    return true;
}

bool parse_q0(const std::string &val, JointArray *q, std::string *err)
{
    std::stringstream ss(val);
    std::string item;
    int n = 0;
    while (std::getline(ss, item, ',')) {
        double v = 0.0;
        if (n >= kNumJoints || !to_double(item, &v)) {
            *err = "--q0: expected 7 comma-separated numbers [rad], got '" + val + "'";
            return false;
        }
        (*q)[static_cast<size_t>(n++)] = v;
    }
    if (n != kNumJoints) {
        *err = "--q0: expected 7 comma-separated numbers [rad], got '" + val + "'";
        return false;
    }
    return true;
}

// One option with its value (the option's full name `a`, e.g. "--period").
bool apply(const std::string &a, const std::string &v, Options *o, std::string *err)
{
    bool ok = true;
    double x = 0.0;
    if (a == "--urdf") {
        o->urdf = v;
    } else if (a == "--trace") {
        o->trace = v;
    } else if (a == "--cell") {
        o->cell = v;
    } else if (a == "--lcm-url") {
        o->lcm_url = v;
    } else if (a == "--phase-offset") {
        ok = number(a, v, -1e6, false, 1e6, false, &o->phase_offset, err);
    } else if (a == "--duration") {
        ok = number(a, v, 0.0, false, 1e6, false, &o->duration, err);
    } else if (a == "--period") {
        ok = number(a, v, 0.0, true, 0.1, false, &o->period, err);
        const double us = o->period * 1e6;
        if (ok && std::fabs(us - std::round(us)) > 1e-6) {
            *err = "--period: must be a whole number of microseconds, got '" + v + "'";
            ok = false;
        }
    } else if (a == "--skeleton-rate") {
        ok = number(a, v, 0.0, true, 1000.0, false, &o->skeleton_rate, err);
    } else if (a == "--jitter") {
        ok = number(a, v, 0.0, false, 1.0, true, &o->jitter, err);
    } else if (a == "--dropout") {
        ok = number(a, v, 0.0, false, 1.0, false, &o->dropout, err);
    } else if (a == "--timeout") {
        ok = number(a, v, 0.0, true, 3600.0, false, &o->timeout, err);
    } else if (a == "--start-timeout") {
        ok = number(a, v, 0.0, true, 3600.0, false, &o->start_timeout, err);
    } else if (a == "--source-id") {
        ok = number(a, v, 0.0, false, 2147483647.0, false, &x, err) && (x == std::floor(x));
        if (!ok && err->empty()) {
            *err = "--source-id: expected a non-negative integer, got '" + v + "'";
        }
        o->source_id = static_cast<int32_t>(x);
    } else if (a == "--cell-id") {
        ok = number(a, v, 0.0, false, 2147483647.0, false, &x, err) && (x == std::floor(x));
        if (!ok && err->empty()) {
            *err = "--cell-id: expected a non-negative integer, got '" + v + "'";
        }
        o->cell_id = static_cast<int32_t>(x);
    } else if (a == "--key") {
        o->key_file = v;
    } else if (a == "--seed") {
        ok = to_u64(v, &o->seed);
        if (!ok) {
            *err = "--seed: expected a non-negative integer, got '" + v + "'";
        }
    } else if (a == "--q0") {
        ok = parse_q0(v, &o->q0, err);
        o->have_q0 = ok;
    } else if (a == "--control-mode") {
        if (v == "position" || v == "velocity") {
            o->mode = (v == "position") ? ControlMode::kPosition : ControlMode::kVelocity;
        } else {
            *err = "--control-mode: expected 'position' or 'velocity', got '" + v + "'";
            ok = false;
        }
    }
    return ok;
}

// The long options: flags first, then those with a value (getopt_long's val = index + kFirst).
constexpr int kFirst = 256;
const struct option kOptions[] = {
    {"help", no_argument, nullptr, kFirst + 0},        {"lockstep", no_argument, nullptr, kFirst + 1},
    {"free-run", no_argument, nullptr, kFirst + 2},    {"urdf", required_argument, nullptr, kFirst + 3},
    {"trace", required_argument, nullptr, kFirst + 4}, {"cell", required_argument, nullptr, kFirst + 5},
    {"phase-offset", required_argument, nullptr, kFirst + 6},
    {"duration", required_argument, nullptr, kFirst + 7},
    {"period", required_argument, nullptr, kFirst + 8},
    {"skeleton-rate", required_argument, nullptr, kFirst + 9},
    {"jitter", required_argument, nullptr, kFirst + 10},
    {"dropout", required_argument, nullptr, kFirst + 11},
    {"seed", required_argument, nullptr, kFirst + 12},
    {"q0", required_argument, nullptr, kFirst + 13},
    {"control-mode", required_argument, nullptr, kFirst + 14},
    {"timeout", required_argument, nullptr, kFirst + 15},
    {"start-timeout", required_argument, nullptr, kFirst + 16},
    {"lcm-url", required_argument, nullptr, kFirst + 17},
    {"source-id", required_argument, nullptr, kFirst + 18},
    {"cell-id", required_argument, nullptr, kFirst + 19},
    {"key", required_argument, nullptr, kFirst + 20},
    {nullptr, 0, nullptr, 0},
};

// getopt_long also takes an unambiguous prefix ("--dur"); hostsim takes only full names.
bool spelled_out(const char *typed, const char *name)
{
    const size_t n = std::strlen(name);
    return std::strncmp(typed, "--", 2) == 0 && std::strncmp(typed + 2, name, n) == 0 &&
           (typed[2 + n] == '\0' || typed[2 + n] == '=');
}

} // namespace

bool parse_options(int argc, char **argv, Options *o, std::string *err)
{
    *o = Options();
    err->clear();
    optind = 0; // glibc: start afresh (parse_options may run more than once in a process)
    opterr = 0; // the messages are ours
    for (;;) {
        const int at = (optind == 0) ? 1 : optind; // the argument being parsed
        int index = -1;
        const int c = getopt_long(argc, argv, "+:h", kOptions, &index); // +: no permutation
        if (c == -1) {
            break;
        }
        const std::string typed = (at < argc) ? argv[at] : "";
        if (c == '?') {
            *err = "unknown option '" + typed + "' (see --help)";
            return false;
        }
        if (c == ':') {
            *err = typed + ": missing value";
            return false;
        }
        if (c == 'h') {
            o->help = true;
            continue;
        }
        const struct option &opt = kOptions[c - kFirst];
        if (!spelled_out(typed.c_str(), opt.name)) {
            *err = "unknown option '" + typed + "' (options are spelled out in full; see --help)";
            return false;
        }
        const std::string name = std::string("--") + opt.name;
        if (c == kFirst + 0) {
            o->help = true;
        } else if (c == kFirst + 1 || c == kFirst + 2) {
            o->lockstep = (c == kFirst + 1);
        } else if (!apply(name, optarg, o, err)) {
            return false;
        }
    }
    if (optind < argc) {
        *err = "unexpected argument '" + std::string(argv[optind]) + "' (see --help)";
        return false;
    }
    return true;
}

} // namespace hostsim

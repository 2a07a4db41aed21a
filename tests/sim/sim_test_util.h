// tests/sim/sim_test_util.h - helpers for the hostsim tests: build trace CSV text.
#ifndef SIM_TEST_UTIL_H
#define SIM_TEST_UTIL_H

#include <cmath>
#include <cstdio>
#include <functional>
#include <sstream>
#include <string>

#include "hostsim/trace.h"

namespace simtest {

inline std::string trace_header()
{
    std::string h = "t";
    for (int j = 0; j < hostsim::kNumSkelJoints; j++) {
        for (const char *a : {"_x", "_y", "_z"}) {
            h += std::string(",") + hostsim::skel_joint_name(j) + a;
        }
    }
    return h + ",valid\n";
}

// One row: joint j coordinate a = f(j, a); `valid` as text ("1", "0", "").
inline std::string trace_row(double t, const std::function<double(int, int)> &f, const std::string &valid = "1")
{
    std::ostringstream os;
    os.precision(17);
    os << t;
    for (int j = 0; j < hostsim::kNumSkelJoints; j++) {
        for (int a = 0; a < 3; a++) {
            const double v = f(j, a);
            os << ",";
            if (!std::isnan(v)) {
                os << v;
            }
        }
    }
    os << "," << valid << "\n";
    return os.str();
}

// A person whose joint j coordinate a moves linearly: base + j/10 + a/100 + rate * t.
inline std::function<double(int, int)> linear_person(double t, double rate)
{
    return [t, rate](int j, int a) { return 0.1 * j + 0.01 * a + rate * t; };
}

inline std::string write_temp(const std::string &text, const char *suffix)
{
    char path[] = "/tmp/hostsim_test_XXXXXX";
    const int fd = mkstemp(path);
    if (fd < 0) {
        return std::string();
    }
    FILE *f = fdopen(fd, "w");
    fputs(text.c_str(), f);
    fclose(f);
    const std::string p = std::string(path) + suffix;
    std::rename(path, p.c_str());
    return p;
}

} // namespace simtest

#endif // SIM_TEST_UTIL_H

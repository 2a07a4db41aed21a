// bench_query.cpp - the distance query's capsule-capsule distance against FCL (issue 15 item 5)
// and the whole query on ordinary and adversarial inputs. Prints key=value lines for
// bench/report.py.
//
//   bench_query run [REPS [SEED]]   time everything below, REPS rounds over the same pairs
//   bench_query smoke               agreement only (make test; prints "N passed, N failed")
//
// The pairs: 33 seeded random scenes of 14 robot capsules x 9 human capsules = 4158 capsule
// pairs (segments of 0.05-0.5 m inside a 2 m cube, radii 0.03-0.15 m), every scene one
// safety_dist_query call (the real query's shape: 14 proxies, 9 human volumes, witnesses of
// the group minima, smooth minima). The same pairs go through
//   - the firmware's query: per pair = one query's time / 126 (everything it does per tick);
//   - the query's per-pair distance alone, safety_dist_capsule_lanes (one robot capsule against
//     the 9 human ones per call, packing and validation of the 9 included): per pair = time / 9,
//     distance only, as fcl::distance without nearest points;
//   - the firmware's single-pair routine safety_dist_capsule_capsule (five candidates and the
//     witnesses, the routine the query keeps for the minima);
//   - FCL 0.7 (Debian libfcl-dev): fcl::distance on two CollisionObjectd holding
//     fcl::Capsuled (radius, length along the local z axis, placed at the segment's midpoint
//     with z along the segment), DistanceRequestd with the solver type GST_LIBCCD and
//     GST_INDEP, nearest points off (distance only) and on; objects built once, only the
//     fcl::distance call timed (result cleared each call).
// Agreement: |d_fcl - d_fw| over the pairs that do not overlap (FCL's distance is 0 or
// negative, depending on the request, for overlapping shapes).
// The query alone, timed per call: on the S4-like scenes (random postures of the Panda's 14
// proxies, a person standing in front, arms moved at random) and on the adversarial set
// (bench_adv.h: every proxy within 5 cm of a human volume), same number of calls.
#include <fcl/fcl.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

extern "C" {
#include "bench.h"
#include "bench_adv.h"
#include "safety.h"
}

namespace {

constexpr int N_SCENES = 33;
constexpr int NR = 14;
constexpr int NH = SAFETY_NUM_HUMAN_CAPSULES;
volatile double g_sink;

struct Scene {
    safety_robot_caps_t rob;
    safety_capsule_t hum[NH];
};

fw_vec3_t rv(bench_rng_t *r, double lo, double hi)
{
    return fw_v3(bench_rng_uniform(r, lo, hi), bench_rng_uniform(r, lo, hi), bench_rng_uniform(r, lo, hi));
}

safety_capsule_t random_capsule(bench_rng_t *r)
{
    safety_capsule_t c;
    c.a = rv(r, -1.0, 1.0);
    fw_vec3_t dir = fw_v3(bench_rng_normal(r), bench_rng_normal(r), bench_rng_normal(r));
    dir = fw_v3_normalize(dir, 1e-12);
    c.b = fw_v3_axpy(c.a, bench_rng_uniform(r, 0.05, 0.5), dir);
    c.radius = bench_rng_uniform(r, 0.03, 0.15);
    c.active = true;
    return c;
}

std::vector<Scene> random_scenes(uint64_t seed)
{
    bench_rng_t r;
    bench_rng_seed(&r, seed * 7919u + 15u);
    std::vector<Scene> s(N_SCENES);
    for (Scene &sc : s) {
        std::memset(&sc.rob, 0, sizeof sc.rob);
        sc.rob.n = NR;
        for (int k = 0; k < NR; k++) {
            sc.rob.cap[k] = random_capsule(&r);
            sc.rob.group[k] = static_cast<uint8_t>(k * 3 / NR);
            sc.rob.link[k] = static_cast<uint8_t>(k / 2);
        }
        for (int c = 0; c < NH; c++) {
            sc.hum[c] = random_capsule(&r);
        }
    }
    return s;
}

// FCL objects for one capsule: Capsuled(radius, length) is centred at the origin along z.
std::unique_ptr<fcl::CollisionObjectd> fcl_capsule(const safety_capsule_t &c)
{
    const Eigen::Vector3d a(c.a.v[0], c.a.v[1], c.a.v[2]), b(c.b.v[0], c.b.v[1], c.b.v[2]);
    const Eigen::Vector3d d = b - a;
    const double len = d.norm();
    auto shape = std::make_shared<fcl::Capsuled>(c.radius, len);
    fcl::Transform3d T = fcl::Transform3d::Identity();
    T.translation() = 0.5 * (a + b);
    T.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), d / len).toRotationMatrix();
    return std::make_unique<fcl::CollisionObjectd>(shape, T);
}

struct Stats {
    double median, p99, min;
};

Stats stats(std::vector<double> v)
{
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return {v[n / 2], v[std::min(n - 1, static_cast<size_t>(0.99 * static_cast<double>(n)))], v[0]};
}

void print_stats(const char *key, const Stats &s)
{
    std::printf("%s.median=%.2f\n%s.p99=%.2f\n%s.min=%.2f\n", key, s.median, key, s.p99, key, s.min);
}

// ---------------------------------------------------------------- S4-like and adversarial scenes
void posed_robot(bench_rng_t *r, const fw_ctrl_cfg_t *cfg, fw_real q[PANDA_NUM_JOINTS], safety_robot_caps_t *rob)
{
    for (uint32_t i = 0; i < PANDA_NUM_JOINTS; i++) {
        const double lo = PANDA_JOINT_LIMITS[i].q_min, hi = PANDA_JOINT_LIMITS[i].q_max, m = 0.1 * (hi - lo);
        q[i] = bench_rng_uniform(r, lo + m, hi - m);
    }
    kin_frames_t f;
    (void)kin_fk(&cfg->kin, q, &f);
    (void)safety_proxies_pose(&cfg->safety.proxies, &cfg->safety.T_W_B, &f, rob);
}

int cmd_run(int reps, uint64_t seed)
{
    std::printf("pinned_cpu=%d\n", bench_pin_last_cpu());
    std::printf("fcl_version=%s\n", FCL_VERSION);
    const std::vector<Scene> sc = random_scenes(seed);
    const int n_pairs = N_SCENES * NR * NH;
    std::printf("pairs=%d\nscenes=%d\nreps=%d\n", n_pairs, N_SCENES, reps);
    // FCL objects and agreement
    std::vector<std::unique_ptr<fcl::CollisionObjectd>> fr, fh;
    for (const Scene &s : sc) {
        for (int k = 0; k < NR; k++) fr.push_back(fcl_capsule(s.rob.cap[k]));
        for (int c = 0; c < NH; c++) fh.push_back(fcl_capsule(s.hum[c]));
    }
    const fcl::GJKSolverType solvers[2] = {fcl::GST_LIBCCD, fcl::GST_INDEP};
    const char *sname[2] = {"libccd", "indep"};
    double maxdiff[2] = {0.0, 0.0};
    int separated = 0;
    for (int i = 0; i < N_SCENES; i++) {
        for (int k = 0; k < NR; k++) {
            for (int c = 0; c < NH; c++) {
                const safety_capsule_t &a = sc[i].rob.cap[k], &b = sc[i].hum[c];
                safety_dist_t d;
                (void)safety_dist_capsule_capsule(a.a, a.b, a.radius, b.a, b.b, b.radius, &d);
                if (!(d.d > 1e-9)) continue;
                separated += 1;
                for (int s = 0; s < 2; s++) {
                    fcl::DistanceRequestd req(false, false, 0.0, 0.0, 1e-6, solvers[s]);
                    fcl::DistanceResultd res;
                    fcl::distance(fr[i * NR + k].get(), fh[i * NH + c].get(), req, res);
                    maxdiff[s] = std::max(maxdiff[s], std::fabs(res.min_distance - d.d));
                }
            }
        }
    }
    std::printf("separated_pairs=%d\n", separated);
    for (int s = 0; s < 2; s++) std::printf("fcl_%s.max_abs_diff=%.3e\n", sname[s], maxdiff[s]);
    // The query agrees with the single-pair routine on these scenes (the same minimum).
    double qdiff = 0.0;
    safety_dist_cfg_t dcfg;
    safety_dist_cfg_default(&dcfg);
    for (const Scene &s : sc) {
        safety_dist_out_t o;
        (void)safety_dist_query(&dcfg, &s.rob, s.hum, &o);
        double m = 1e9;
        for (int k = 0; k < NR; k++) {
            for (int c = 0; c < NH; c++) {
                safety_dist_t d;
                (void)safety_dist_capsule_capsule(s.rob.cap[k].a, s.rob.cap[k].b, s.rob.cap[k].radius, s.hum[c].a,
                                                  s.hum[c].b, s.hum[c].radius, &d);
                m = std::min(m, static_cast<double>(d.d));
            }
        }
        qdiff = std::max(qdiff, std::fabs(m - o.min.d));
    }
    std::printf("query_vs_pairs.max_abs_diff=%.3e\n", qdiff);
    double ldiff = 0.0;
    for (const Scene &s : sc) {
        for (int k = 0; k < NR; k++) {
            fw_real dl[NH];
            (void)safety_dist_capsule_lanes(&s.rob.cap[k], 0.0, s.hum, dl);
            for (int c = 0; c < NH; c++) {
                safety_dist_t d;
                (void)safety_dist_capsule_capsule(s.rob.cap[k].a, s.rob.cap[k].b, s.rob.cap[k].radius, s.hum[c].a,
                                                  s.hum[c].b, s.hum[c].radius, &d);
                ldiff = std::max(ldiff, std::fabs(static_cast<double>(dl[c] - d.d)));
            }
        }
    }
    std::printf("lanes_vs_pairs.max_abs_diff=%.3e\n", ldiff);

    // Timing, interleaved per scene in each round: query, single pairs, FCL x2 x (nearest off/on).
    std::vector<double> t_query, t_lanes, t_single, t_fcl[2][2];
    for (int rep = 0; rep < reps; rep++) {
        for (int i = 0; i < N_SCENES; i++) {
            safety_dist_out_t o;
            uint64_t t0 = bench_now_ns();
            (void)safety_dist_query(&dcfg, &sc[i].rob, sc[i].hum, &o);
            uint64_t t1 = bench_now_ns();
            g_sink = o.min.d;
            t_query.push_back(static_cast<double>(t1 - t0) / (NR * NH));
            double acc = 0.0;
            t0 = bench_now_ns();
            for (int k = 0; k < NR; k++) {
                fw_real dl[NH];
                (void)safety_dist_capsule_lanes(&sc[i].rob.cap[k], 0.0, sc[i].hum, dl);
                acc += dl[0];
            }
            t1 = bench_now_ns();
            g_sink = acc;
            t_lanes.push_back(static_cast<double>(t1 - t0) / (NR * NH));
            acc = 0.0;
            t0 = bench_now_ns();
            for (int k = 0; k < NR; k++) {
                for (int c = 0; c < NH; c++) {
                    safety_dist_t d;
                    const safety_capsule_t &a = sc[i].rob.cap[k], &b = sc[i].hum[c];
                    (void)safety_dist_capsule_capsule(a.a, a.b, a.radius, b.a, b.b, b.radius, &d);
                    acc += d.d;
                }
            }
            t1 = bench_now_ns();
            g_sink = acc;
            t_single.push_back(static_cast<double>(t1 - t0) / (NR * NH));
            for (int s = 0; s < 2; s++) {
                for (int np = 0; np < 2; np++) {
                    fcl::DistanceRequestd req(np == 1, false, 0.0, 0.0, 1e-6, solvers[s]);
                    fcl::DistanceResultd res;
                    acc = 0.0;
                    t0 = bench_now_ns();
                    for (int k = 0; k < NR; k++) {
                        for (int c = 0; c < NH; c++) {
                            res.clear();
                            fcl::distance(fr[i * NR + k].get(), fh[i * NH + c].get(), req, res);
                            acc += res.min_distance;
                        }
                    }
                    t1 = bench_now_ns();
                    g_sink = acc;
                    t_fcl[s][np].push_back(static_cast<double>(t1 - t0) / (NR * NH));
                }
            }
        }
    }
    print_stats("pair_query_ns", stats(t_query));
    print_stats("pair_lanes_ns", stats(t_lanes));
    print_stats("pair_single_ns", stats(t_single));
    for (int s = 0; s < 2; s++) {
        char key[64];
        std::snprintf(key, sizeof key, "pair_fcl_%s_ns", sname[s]);
        print_stats(key, stats(t_fcl[s][0]));
        std::snprintf(key, sizeof key, "pair_fcl_%s_points_ns", sname[s]);
        print_stats(key, stats(t_fcl[s][1]));
    }

    // The whole query on S4-like scenes and on the adversarial set, per call.
    fw_ctrl_cfg_t cfg;
    (void)fw_ctrl_cfg_default(&cfg, BENCH_SCENARIO, BENCH_DT);
    bench_rng_t r;
    bench_rng_seed(&r, seed * 31u + 7u);
    const int n_q = 4000;
    std::vector<double> tq[2];
    int covered = 0, pairs_adv = 0;
    double worst_cover = -1e9;
    for (int i = 0; i < n_q; i++) {
        for (int kind = 0; kind < 2; kind++) {
            fw_real q[PANDA_NUM_JOINTS];
            safety_robot_caps_t rob;
            posed_robot(&r, &cfg, q, &rob);
            fw_vec3_t p[SAFETY_NUM_SKEL_JOINTS];
            if (kind == 0) {
                // a person in front of the table, arms anywhere within 0.4 m
                const fw_vec3_t hc = fw_v3(bench_rng_uniform(&r, 0.0, 0.7), bench_rng_uniform(&r, -1.2, -0.6), 0.95);
                for (uint32_t j = 0; j < SAFETY_NUM_SKEL_JOINTS; j++) p[j] = fw_v3_add(hc, rv(&r, -0.4, 0.4));
            } else {
                (void)bench_adv_joints(&cfg, q, BENCH_ADV_GAP, p);
            }
            safety_capsule_t hum[NH];
            safety_human_capsules(&cfg.safety.human, p, hum);
            if (kind == 1) {
                const double cov = bench_adv_coverage(&rob, hum);
                worst_cover = std::max(worst_cover, cov);
                covered += cov <= 0.05;
            }
            safety_dist_out_t o;
            const uint64_t t0 = bench_now_ns();
            (void)safety_dist_query(&dcfg, &rob, hum, &o);
            const uint64_t t1 = bench_now_ns();
            g_sink = o.d_smooth;
            if (kind == 1) pairs_adv = static_cast<int>(o.pairs);
            tq[kind].push_back(static_cast<double>(t1 - t0));
        }
    }
    std::printf("query_calls=%d\nquery_adv.covered=%d\nquery_adv.worst_cover_m=%.4f\nquery_adv.pairs=%d\n", n_q, covered,
                worst_cover, pairs_adv);
    print_stats("query_s4_ns", stats(tq[0]));
    print_stats("query_adv_ns", stats(tq[1]));
    return 0;
}

int cmd_smoke()
{
    const std::vector<Scene> sc = random_scenes(3);
    double maxdiff = 0.0;
    int n = 0;
    for (int k = 0; k < NR; k++) {
        for (int c = 0; c < NH; c++) {
            const safety_capsule_t &a = sc[0].rob.cap[k], &b = sc[0].hum[c];
            safety_dist_t d;
            (void)safety_dist_capsule_capsule(a.a, a.b, a.radius, b.a, b.b, b.radius, &d);
            if (!(d.d > 1e-9)) continue;
            auto oa = fcl_capsule(a), ob = fcl_capsule(b);
            fcl::DistanceRequestd req(false, false, 0.0, 0.0, 1e-6, fcl::GST_LIBCCD);
            fcl::DistanceResultd res;
            fcl::distance(oa.get(), ob.get(), req, res);
            maxdiff = std::max(maxdiff, std::fabs(res.min_distance - d.d));
            n++;
        }
    }
    const bool ok = n > 0 && maxdiff <= 1e-9;
    std::printf("%s firmware and FCL capsule distances agree on %d separated pairs (max diff %.2e <= 1e-9)\n",
                ok ? "ok  " : "FAIL", n, maxdiff);
    std::printf("bench-query-smoke: %d passed, %d failed\n", ok ? 1 : 0, ok ? 0 : 1);
    return ok ? 0 : 1;
}

}  // namespace

int main(int argc, char **argv)
{
    const char *cmd = argc > 1 ? argv[1] : "";
    if (std::strcmp(cmd, "run") == 0) {
        const int reps = argc > 2 ? std::atoi(argv[2]) : 200;
        const uint64_t seed = argc > 3 ? std::strtoull(argv[3], nullptr, 10) : 1u;
        return cmd_run(reps > 0 ? reps : 200, seed);
    }
    if (std::strcmp(cmd, "smoke") == 0) {
        return cmd_smoke();
    }
    std::fprintf(stderr, "usage: bench_query run [REPS [SEED]] | smoke\n");
    return 2;
}

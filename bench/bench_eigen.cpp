// bench_eigen.cpp - the firmware's FK + Jacobian + SVD + DLS + null-space work against a
// reference written with Eigen, on the same seeded random inputs, measured in the same run
// (make bench, item 2 of issue 9). Prints key=value lines for bench/report.py.
//
//   bench_eigen run [CALLS [SEED]]   time both (interleaved per input, order alternating)
//   bench_eigen smoke                agreement only (make test; prints "N passed, N failed")
//
// The work, for a joint vector q, a task twist xdot (m rows) and a secondary b (7):
//   FK (modified DH, all 7 link frames + flange) and the 6x7 geometric Jacobian at the flange,
//   J_t = rows of J (m = 3: S1..S4's translational task, m = 6: the full pose task),
//   J_t = U S V^T, rank r (s_i > max(m, n) eps s_0), f_i = s_i / (s_i^2 + lambda^2),
//   qdot = V diag(f) U^T xdot + (I - V_r V_r^T) b.
// Firmware: kin_fk, kin_jacobian, ik_svd_thin (what ik_step uses since issue 15: no completion
// of V), ik_svd_rank, ik_dls_apply, ik_nullspace_projector (N = I - V_r V_r^T), fw_mat_apply.
// Eigen: Matrix4d products, JacobiSVD<Matrix<double,m,7>> (ComputeFullU | ComputeFullV), the
// same formulas with Eigen expressions. Both in double, -O2, SSE2 only.
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <vector>

extern "C" {
#include "bench.h"
#include "ik.h"
#include "kin.h"
#include "panda_model.h"
}

namespace {

constexpr double LAMBDA = 0.05;  // DLS damping [m/s per rad/s]: the same in both
constexpr int NJ = 7;

struct Input {
    double q[NJ];
    double xdot[6];
    double b[NJ];
};

// ------------------------------------------------------------------------- Eigen reference
template <int M>
struct EigenRef {
    using Mat6x7 = Eigen::Matrix<double, 6, NJ>;
    using MatMx7 = Eigen::Matrix<double, M, NJ>;
    using Vec7 = Eigen::Matrix<double, NJ, 1>;

    // A_i = Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(q_i) Tz(d_i) as one product of elementary transforms.
    static Eigen::Matrix4d mdh(double a, double alpha, double d, double q)
    {
        Eigen::Matrix4d Rx = Eigen::Matrix4d::Identity(), Tx = Eigen::Matrix4d::Identity();
        Eigen::Matrix4d Rz = Eigen::Matrix4d::Identity(), Tz = Eigen::Matrix4d::Identity();
        const double ca = std::cos(alpha), sa = std::sin(alpha), cq = std::cos(q), sq = std::sin(q);
        Rx(1, 1) = ca; Rx(1, 2) = -sa; Rx(2, 1) = sa; Rx(2, 2) = ca;
        Tx(0, 3) = a;
        Rz(0, 0) = cq; Rz(0, 1) = -sq; Rz(1, 0) = sq; Rz(1, 1) = cq;
        Tz(2, 3) = d;
        return Rx * Tx * Rz * Tz;
    }

    static Mat6x7 jacobian(const double q[NJ])
    {
        Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
        Eigen::Vector3d z[NJ], p[NJ];
        for (int i = 0; i < NJ; i++) {
            T = T * mdh(PANDA_MDH[i].a_prev, PANDA_MDH[i].alpha_prev, PANDA_MDH[i].d, q[i]);
            z[i] = T.block<3, 1>(0, 2);
            p[i] = T.block<3, 1>(0, 3);
        }
        Eigen::Matrix4d TF = Eigen::Matrix4d::Identity();
        TF(2, 3) = PANDA_D_FLANGE;
        T = T * TF;  // identity tool: the TCP is the flange (S4's kin configuration)
        const Eigen::Vector3d pT = T.block<3, 1>(0, 3);
        Mat6x7 J;
        for (int i = 0; i < NJ; i++) {
            J.template block<3, 1>(0, i) = z[i].cross(pT - p[i]);
            J.template block<3, 1>(3, i) = z[i];
        }
        return J;
    }

    static Vec7 solve(const Input &in)
    {
        const Mat6x7 J6 = jacobian(in.q);
        const MatMx7 J = J6.template topRows<M>();
        Eigen::JacobiSVD<MatMx7> svd(J, Eigen::ComputeFullU | Eigen::ComputeFullV);
        const auto &s = svd.singularValues();
        const auto &U = svd.matrixU();
        const auto &V = svd.matrixV();
        const double tol = double(NJ) * std::numeric_limits<double>::epsilon() * s(0);
        int r = 0;
        while (r < M && s(r) > tol) {
            r++;
        }
        const Eigen::Map<const Eigen::Matrix<double, M, 1>> x(in.xdot);
        const Eigen::Map<const Vec7> b(in.b);
        const Eigen::Matrix<double, M, 1> ux = U.transpose() * x;
        Eigen::Matrix<double, M, 1> fu = Eigen::Matrix<double, M, 1>::Zero();
        for (int i = 0; i < r; i++) {
            fu(i) = s(i) / (s(i) * s(i) + LAMBDA * LAMBDA) * ux(i);
        }
        Eigen::Matrix<double, NJ, NJ> N = Eigen::Matrix<double, NJ, NJ>::Identity();
        N.noalias() -= V.leftCols(r) * V.leftCols(r).transpose();
        return V.template leftCols<M>() * fu + N * b;
    }

    static Mat6x7 fkj(const Input &in) { return jacobian(in.q); }

    static double svd_only(const Mat6x7 &J6)
    {
        Eigen::JacobiSVD<MatMx7> svd(J6.template topRows<M>(), Eigen::ComputeFullU | Eigen::ComputeFullV);
        return svd.singularValues()(M - 1) + svd.matrixV()(0, 0);
    }
};

// ------------------------------------------------------------------------------ firmware
template <int M>
struct Fw {
    static void fkj(const Input &in, fw_mat_t *J)
    {
        static const kin_cfg_t kcfg = kin_cfg_default();
        kin_frames_t f;
        (void)kin_fk(&kcfg, in.q, &f);
        (void)kin_jacobian(&f, KIN_FRAME_BASE, J);
    }

    static void solve(const Input &in, double qdot[NJ])
    {
        fw_mat_t J6, Jt, N;
        fkj(in, &J6);
        (void)fw_mat_zero(&Jt, M, NJ);
        for (int r = 0; r < M; r++) {
            for (int c = 0; c < NJ; c++) {
                Jt.a[r][c] = J6.a[r][c];
            }
        }
        ik_svd_t svd;
        (void)ik_svd_thin(&Jt, &svd);
        const uint32_t rank = ik_svd_rank(&svd, 0.0);
        fw_vec_t x, qt, b, nb;
        (void)fw_vec_from_array(&x, M, in.xdot);
        (void)fw_vec_from_array(&b, NJ, in.b);
        (void)ik_dls_apply(&svd, rank, LAMBDA, 0.0, &x, &qt);
        (void)ik_nullspace_projector(&svd, rank, &N);
        (void)fw_mat_apply(&N, &b, &nb);
        for (int i = 0; i < NJ; i++) {
            qdot[i] = qt.v[i] + nb.v[i];
        }
    }

    static double svd_only(const fw_mat_t &J6)
    {
        fw_mat_t Jt;
        (void)fw_mat_zero(&Jt, M, NJ);
        for (int r = 0; r < M; r++) {
            for (int c = 0; c < NJ; c++) {
                Jt.a[r][c] = J6.a[r][c];
            }
        }
        ik_svd_t svd;
        (void)ik_svd_thin(&Jt, &svd);
        return svd.s[M - 1] + svd.V.a[0][0];
    }
};

std::vector<Input> make_inputs(size_t n, uint64_t seed)
{
    bench_rng_t r;
    bench_rng_seed(&r, seed);
    std::vector<Input> v(n);
    for (auto &in : v) {
        for (int i = 0; i < NJ; i++) {
            const double lo = PANDA_JOINT_LIMITS[i].q_min, hi = PANDA_JOINT_LIMITS[i].q_max;
            in.q[i] = bench_rng_uniform(&r, lo, hi);
            in.b[i] = 0.2 * bench_rng_normal(&r);
        }
        for (double &x : in.xdot) {
            x = 0.3 * bench_rng_normal(&r);
        }
    }
    return v;
}

volatile double g_sink;

struct Pair {
    std::vector<uint32_t> fw, eig;
};

// Per-call times of the firmware and Eigen versions of `work`, interleaved input by input with
// the order alternating, so drift and cache state affect both the same way.
template <typename F, typename E>
Pair time_pair(const std::vector<Input> &in, size_t calls, F fw, E eig)
{
    Pair p;
    p.fw.resize(calls);
    p.eig.resize(calls);
    double sink = 0.0;
    for (size_t k = 0; k < calls; k++) {
        const Input &x = in[k % in.size()];
        for (int half = 0; half < 2; half++) {
            const bool fw_now = ((k & 1u) == 0u) == (half == 0);
            const uint64_t t0 = bench_now_ns();
            sink += fw_now ? fw(x) : eig(x);
            const uint64_t t1 = bench_now_ns();
            (fw_now ? p.fw : p.eig)[k] = static_cast<uint32_t>(t1 - t0);
        }
    }
    g_sink = sink;
    return p;
}

void print_pair(const char *name, Pair &p)
{
    bench_stats_t f = bench_stats(p.fw.data(), p.fw.size());
    bench_stats_t e = bench_stats(p.eig.data(), p.eig.size());
    std::string a = std::string(name) + ".fw", b = std::string(name) + ".eigen";
    bench_stats_print(a.c_str(), &f);
    bench_stats_print(b.c_str(), &e);
    std::printf("%s.ratio_median=%.3f\n", name, e.median / f.median);
}

// max |qdot_fw - qdot_eigen| over the inputs, and max |qdot| for scale.
template <int M>
void agreement(const std::vector<Input> &in, double *max_diff, double *max_norm, size_t *rank_deficient)
{
    *max_diff = 0.0;
    *max_norm = 0.0;
    *rank_deficient = 0;
    for (const Input &x : in) {
        double q_fw[NJ];
        Fw<M>::solve(x, q_fw);
        const auto q_e = EigenRef<M>::solve(x);
        for (int i = 0; i < NJ; i++) {
            *max_diff = std::max(*max_diff, std::fabs(q_fw[i] - q_e(i)));
            *max_norm = std::max(*max_norm, std::fabs(q_e(i)));
        }
        fw_mat_t J6;
        Fw<M>::fkj(x, &J6);
        fw_mat_t Jt;
        (void)fw_mat_zero(&Jt, M, NJ);
        for (int r = 0; r < M; r++) {
            for (int c = 0; c < NJ; c++) {
                Jt.a[r][c] = J6.a[r][c];
            }
        }
        ik_svd_t svd;
        (void)ik_svd_thin(&Jt, &svd);
        *rank_deficient += (ik_svd_rank(&svd, 0.0) < static_cast<uint32_t>(M));
    }
}

template <int M>
void run_task(const char *tag, const std::vector<Input> &in, size_t calls)
{
    double d, n;
    size_t rd;
    agreement<M>(in, &d, &n, &rd);
    std::printf("%s.max_abs_diff=%.3e\n%s.max_abs_qdot=%.3e\n%s.rank_deficient=%zu\n%s.inputs=%zu\n", tag, d, tag,
                n, tag, rd, tag, in.size());
    std::string name = std::string(tag) + ".solve";
    Pair p = time_pair(
        in, calls,
        [](const Input &x) {
            double q[NJ];
            Fw<M>::solve(x, q);
            return q[0] + q[6];
        },
        [](const Input &x) {
            const auto q = EigenRef<M>::solve(x);
            return q(0) + q(6);
        });
    print_pair(name.c_str(), p);
    // the SVD alone (same Jacobians)
    std::vector<fw_mat_t> Jf(in.size());
    std::vector<typename EigenRef<M>::Mat6x7> Je(in.size());
    for (size_t i = 0; i < in.size(); i++) {
        Fw<M>::fkj(in[i], &Jf[i]);
        Je[i] = EigenRef<M>::fkj(in[i]);
    }
    name = std::string(tag) + ".svd";
    Pair s = time_pair(
        in, calls,
        [&](const Input &x) { return Fw<M>::svd_only(Jf[static_cast<size_t>(&x - in.data())]); },
        [&](const Input &x) { return EigenRef<M>::svd_only(Je[static_cast<size_t>(&x - in.data())]); });
    print_pair(name.c_str(), s);
}

int cmd_run(size_t calls, uint64_t seed)
{
    std::printf("pinned_cpu=%d\n", bench_pin_last_cpu());
    std::printf("eigen_version=%d.%d.%d\nlambda=%.3f\ncalls=%zu\n", EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION,
                EIGEN_MINOR_VERSION, LAMBDA, calls);
    const std::vector<Input> in = make_inputs(4096, seed);
    // warm-up of both paths
    for (const Input &x : in) {
        double q[NJ];
        Fw<3>::solve(x, q);
        g_sink = EigenRef<3>::solve(x)(0) + q[0];
        Fw<6>::solve(x, q);
        g_sink = EigenRef<6>::solve(x)(0) + q[0];
    }
    Pair fk = time_pair(
        in, calls,
        [](const Input &x) {
            fw_mat_t J;
            Fw<3>::fkj(x, &J);
            return J.a[0][0];
        },
        [](const Input &x) { return EigenRef<3>::fkj(x)(0, 0); });
    print_pair("fkj", fk);
    // FK + J of both agree (the task solves below build on them)
    double dj = 0.0;
    for (const Input &x : in) {
        fw_mat_t J;
        Fw<3>::fkj(x, &J);
        const auto Je = EigenRef<3>::fkj(x);
        for (int r = 0; r < 6; r++) {
            for (int c = 0; c < NJ; c++) {
                dj = std::max(dj, std::fabs(J.a[r][c] - Je(r, c)));
            }
        }
    }
    std::printf("fkj.max_abs_diff=%.3e\n", dj);
    run_task<3>("t3", in, calls);
    run_task<6>("t6", in, calls);
    return 0;
}

int cmd_smoke()
{
    const std::vector<Input> in = make_inputs(300, 7);
    int pass = 0, fail = 0;
    double d, n;
    size_t rd;
    agreement<3>(in, &d, &n, &rd);
    const bool ok3 = d <= 1e-9;
    std::printf("%s firmware and Eigen give the same qdot, 3x7 task, 300 random inputs (max diff %.2e <= 1e-9)\n",
                ok3 ? "ok  " : "FAIL", d);
    (ok3 ? pass : fail)++;
    agreement<6>(in, &d, &n, &rd);
    const bool ok6 = d <= 1e-9;
    std::printf("%s firmware and Eigen give the same qdot, 6x7 task, 300 random inputs (max diff %.2e <= 1e-9)\n",
                ok6 ? "ok  " : "FAIL", d);
    (ok6 ? pass : fail)++;
    std::printf("bench-eigen-smoke: %d passed, %d failed\n", pass, fail);
    return fail == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char **argv)
{
    const char *cmd = argc > 1 ? argv[1] : "";
    if (std::strcmp(cmd, "run") == 0) {
        const size_t calls = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 200000u;
        const uint64_t seed = argc > 3 ? std::strtoull(argv[3], nullptr, 10) : 1u;
        return cmd_run(calls == 0 ? 200000u : calls, seed);
    }
    if (std::strcmp(cmd, "smoke") == 0) {
        return cmd_smoke();
    }
    std::fprintf(stderr, "usage: bench_eigen run [CALLS [SEED]] | smoke\n");
    return 2;
}

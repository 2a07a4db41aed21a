// campaign_truth.cpp - ground truth on hostsim's URDF chain and FCL (see campaign_truth.h).
#include "campaign_truth.h"

#include <algorithm>
#include <cmath>

#include "hostsim/mannequin.h"

namespace campaign {

using Eigen::Isometry3d;
using Eigen::Vector3d;

namespace {
// Distance between segments p0-p1 and q0-q1 [m] (closest points by clamped parameters, the
// standard construction: Ericson, Real-Time Collision Detection, 5.1.9). Used only as a lower
// bound for pruning: a cylinder lies inside the capsule of its axis and radius.
double segment_distance(const Vector3d &p0, const Vector3d &p1, const Vector3d &q0, const Vector3d &q1)
{
    const Vector3d d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
    const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
    double s = 0.0, t = 0.0;
    if (a <= 1e-18 && e <= 1e-18) {
        return r.norm();
    }
    if (a <= 1e-18) {
        t = std::clamp(f / e, 0.0, 1.0);
    } else {
        const double c = d1.dot(r);
        if (e <= 1e-18) {
            s = std::clamp(-c / a, 0.0, 1.0);
        } else {
            const double b = d1.dot(d2), den = a * e - b * b;
            s = (den > 1e-18) ? std::clamp((b * f - c * e) / den, 0.0, 1.0) : 0.0;
            t = (b * s + f) / e;
            if (t < 0.0) {
                t = 0.0;
                s = std::clamp(-c / a, 0.0, 1.0);
            } else if (t > 1.0) {
                t = 1.0;
                s = std::clamp((b - c) / a, 0.0, 1.0);
            }
        }
    }
    return ((p0 + s * d1) - (q0 + t * d2)).norm();
}
} // namespace

bool Truth::init(const std::string &urdf_path, const std::string &cell_path, const Isometry3d &T_W_B,
                 const Isometry3d &T_F_T, std::string *err)
{
    if (!hostsim::load_robot_urdf(urdf_path, &model_, err)) {
        return false;
    }
    if (!hostsim::load_cell_json(cell_path, &cell_, err)) {
        return false;
    }
    if (!model_.find_merged("panda_flange", &flange_link_, &T_L_F_)) {
        *err = urdf_path + ": no panda_flange";
        return false;
    }
    T_W_B_ = T_W_B;
    T_F_T_ = T_F_T;
    shapes_.clear();
    for (size_t l = 0; l < model_.links.size(); l++) {
        for (const hostsim::CollisionShape &s : model_.links[l].shapes) {
            Shape sh;
            sh.link = static_cast<int>(l);
            sh.T_L_S = s.T_L_S;
            sh.radius = s.radius;
            sh.half_length = (s.kind == hostsim::CollisionShape::kSphere) ? 0.0 : 0.5 * s.length;
            sh.convex = (s.kind == hostsim::CollisionShape::kSphere)
                            ? hostsim::Convex::sphere(Vector3d::Zero(), s.radius)
                            : hostsim::Convex::cylinder(Isometry3d::Identity(), s.radius, s.length);
            shapes_.push_back(sh);
        }
    }
    std::array<double, kJoints> q{};
    q[3] = -1.5; // any pose inside the limits; pose_robot is called before every use
    pose_robot(q);
    have_prev_ = false;
    return true;
}

void Truth::pose_robot(const std::array<double, kJoints> &q)
{
    const std::vector<Isometry3d> T_B_L = model_.fk(q);
    T_W_L_prev_ = T_W_L_;
    T_W_L_.resize(T_B_L.size());
    for (size_t l = 0; l < T_B_L.size(); l++) {
        T_W_L_[l] = T_W_B_ * T_B_L[l];
    }
    have_prev_ = T_W_L_prev_.size() == T_W_L_.size();
    for (Shape &s : shapes_) {
        s.c_prev = s.convex.center_W;
        const Isometry3d T = T_W_L_[static_cast<size_t>(s.link)] * s.T_L_S;
        s.convex.T_W_S = T;
        s.convex.center_W = T.translation();
        const Vector3d half = s.half_length * T.linear().col(2); // URDF/FCL: cylinder along z
        s.axis_a_W = T.translation() - half;
        s.axis_b_W = T.translation() + half;
    }
}

void Truth::pose_person(const double p_W[kPersonJoints][3])
{
    hostsim::SkeletonFrame f;
    for (int j = 0; j < kPersonJoints; j++) {
        f.p_W[static_cast<size_t>(j)] = Vector3d(p_W[j][0], p_W[j][1], p_W[j][2]);
        f.joint_valid[static_cast<size_t>(j)] = true;
    }
    f.valid = true;
    part_caps_ = hostsim::mannequin_parts(f, cell_.radii);
    for (size_t h = 0; h < part_caps_.size(); h++) {
        const hostsim::PartCapsule &p = part_caps_[h];
        part_centre_[h] = 0.5 * (p.a_W + p.b_W);
        part_bound_[h] = 0.5 * (p.b_W - p.a_W).norm() + p.radius; // holds the capsule
    }
    parts_built_ = false;
}

void Truth::build_parts() const
{
    if (parts_built_) {
        return;
    }
    parts_.clear();
    for (const hostsim::PartCapsule &p : part_caps_) {
        parts_.push_back((p.a_W == p.b_W) ? hostsim::Convex::sphere(p.a_W, p.radius)
                                          : hostsim::Convex::capsule(p.a_W, p.b_W, p.radius));
    }
    parts_built_ = true;
}

Clearance Truth::clearance(double cutoff) const
{
    struct Pair {
        double lower;
        int s, h;
    };
    std::array<Pair, 256> pairs;
    size_t n = 0;
    double lb_min = 1e9;
    const size_t n_parts = part_caps_.size();
    for (size_t s = 0; s < shapes_.size(); s++) {
        const Shape &sh = shapes_[s];
        const hostsim::Convex &a = sh.convex;
        for (size_t h = 0; h < n_parts; h++) {
            // bounding spheres, then the shape's axis segment (a point for a sphere) against
            // the part's core segment: a lower bound of the pair's distance either way
            double lower = (a.center_W - part_centre_[h]).norm() - a.bound_radius - part_bound_[h];
            if (lower < cutoff) {
                const hostsim::PartCapsule &pc = part_caps_[h];
                lower = segment_distance(sh.axis_a_W, sh.axis_b_W, pc.a_W, pc.b_W) - sh.radius - pc.radius;
            }
            lb_min = std::min(lb_min, lower);
            if (lower < cutoff && n < pairs.size()) {
                pairs[n++] = {lower, static_cast<int>(s), static_cast<int>(h)};
            }
        }
    }
    Clearance c;
    if (n == 0 || shapes_.size() * n_parts > pairs.size()) {
        c.d = lb_min;
        c.exact = false;
        return c;
    }
    build_parts();
    // Every pair with lower >= cutoff is not needed: if the minimum over the listed pairs
    // is below the cutoff it is below their bounds too; if not, the result is reported with
    // exact = false and d = min(best, cutoff-bounded lower bounds).
    std::sort(pairs.begin(), pairs.begin() + static_cast<long>(n), [](const Pair &x, const Pair &y) {
        return x.lower < y.lower || (x.lower == y.lower && (x.s < y.s || (x.s == y.s && x.h < y.h)));
    });
    double best = 1e9;
    for (size_t i = 0; i < n; i++) {
        if (pairs[i].lower >= best) {
            break;
        }
        const hostsim::ShapeDistance d =
            hostsim::shape_distance(shapes_[static_cast<size_t>(pairs[i].s)].convex, parts_[static_cast<size_t>(pairs[i].h)]);
        c.pairs++;
        if (d.distance < best) {
            best = d.distance;
            c.w_robot = d.p1;
            c.w_human = d.p2;
            c.link = shapes_[static_cast<size_t>(pairs[i].s)].link;
        }
    }
    if (best < cutoff) {
        c.d = best;
        c.exact = true;
    } else {
        // the listed pairs are all >= cutoff; the unlisted ones have lower bounds >= cutoff
        c.d = cutoff;
        c.exact = false;
        c.link = -1;
    }
    return c;
}

Clearance Truth::brute_force() const
{
    Clearance c;
    c.d = 1e9;
    c.exact = true;
    build_parts();
    for (const Shape &s : shapes_) {
        for (const hostsim::Convex &b : parts_) {
            const hostsim::ShapeDistance d = hostsim::shape_distance(s.convex, b);
            c.pairs++;
            if (d.distance < c.d) {
                c.d = d.distance;
                c.w_robot = d.p1;
                c.w_human = d.p2;
                c.link = s.link;
            }
        }
    }
    return c;
}

static double rotation_angle(const Eigen::Matrix3d &R) // [rad]
{
    const double c = std::clamp(0.5 * (R.trace() - 1.0), -1.0, 1.0);
    return std::acos(c);
}

double Truth::robot_speed_max(double dt) const
{
    if (!have_prev_) {
        return 0.0;
    }
    std::array<double, 16> w{}; // [rad/s] per link
    for (size_t l = 0; l < T_W_L_.size() && l < w.size(); l++) {
        w[l] = rotation_angle(T_W_L_[l].linear() * T_W_L_prev_[l].linear().transpose()) / dt;
    }
    double v = 0.0;
    for (const Shape &s : shapes_) {
        const size_t l = static_cast<size_t>(s.link);
        v = std::max(v, (s.convex.center_W - s.c_prev).norm() / dt + w[std::min(l, w.size() - 1)] * s.convex.bound_radius);
    }
    return v;
}

double Truth::speed_toward(const Clearance &c, double dt) const
{
    if (!have_prev_ || !c.exact || c.link < 0) {
        return 0.0;
    }
    const size_t l = static_cast<size_t>(c.link);
    const Vector3d p_L = T_W_L_[l].inverse() * c.w_robot;
    const Vector3d v = (c.w_robot - T_W_L_prev_[l] * p_L) / dt;
    const Vector3d d = c.w_human - c.w_robot;
    if (d.norm() < 1e-9) {
        return v.norm(); // touching: any motion counts as toward
    }
    return std::max(0.0, v.dot(d.normalized()));
}

Isometry3d Truth::tcp_W() const { return T_W_L_[static_cast<size_t>(flange_link_)] * T_L_F_ * T_F_T_; }

double Truth::tcp_speed(double dt) const
{
    if (!have_prev_) {
        return 0.0;
    }
    const size_t l = static_cast<size_t>(flange_link_);
    const Vector3d a = (T_W_L_[l] * T_L_F_ * T_F_T_).translation();
    const Vector3d b = (T_W_L_prev_[l] * T_L_F_ * T_F_T_).translation();
    return (a - b).norm() / dt;
}

} // namespace campaign

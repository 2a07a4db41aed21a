// hostsim/truth_distance.cpp - signed distances robot <-> person on FCL (see truth_distance.h).
#include "truth_distance.h"

#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <cmath>
#include <exception>

namespace hostsim {

using Eigen::Isometry3d;
using Eigen::Vector3d;

namespace {

Isometry3d at(const Vector3d &p)
{
    Isometry3d T = Isometry3d::Identity();
    T.translation() = p;
    return T;
}

bool is(const Convex &s, fcl::NODE_TYPE t) { return s.shape->getNodeType() == t; }

// FCL's distance between g1 at T1 and g2 at T2, nearest points in W. signed_distance:
// penetration as a negative distance (FCL's libccd-based GJK + EPA, the only solver with
// it); else FCL's closed forms or its own GJK (GST_INDEP: the libccd-based one fails its
// assertions on a capsule exactly touching a cylinder, measured), <= 0 when they overlap.
double fcl_distance(const Convex::Geometry &g1, const Isometry3d &T1, const Convex::Geometry &g2, const Isometry3d &T2,
                    bool signed_distance, Vector3d *p1, Vector3d *p2)
{
    const double tolerance = signed_distance ? kEpaTolerance : kGjkTolerance;
    const fcl::DistanceRequestd request(true, signed_distance, 0.0, 0.0, tolerance, signed_distance ? fcl::GST_LIBCCD : fcl::GST_INDEP);
    fcl::DistanceResultd result;
    fcl::distance(g1.get(), T1, g2.get(), T2, request, result);
    *p1 = result.nearest_points[0];
    *p2 = result.nearest_points[1];
    return result.min_distance;
}

// Case 2: two sphere-swept shapes (spheres, capsules) that overlap. Their cores' distance by
// FCL's closed forms (point-point, point-segment, segment-segment); cores apart: d = d_core -
// margin1 - margin2, witnesses moved from the core witnesses onto the surfaces. Cores touching:
// their own depth is 0 (the Minkowski difference of points and segments has no interior), so
// d = -(margin1 + margin2) along a normal of the cores' span from the contact point. (FCL's
// EPA is not used: on two concentric spheres it does not terminate.)
ShapeDistance flat_cores_overlapping(const Convex &s1, const Convex &s2)
{
    Vector3d c1, c2;
    const double d_core = fcl_distance(s1.core, s1.T_W_S, s2.core, s2.T_W_S, false, &c1, &c2);
    ShapeDistance r;
    if (d_core > kCoreTouch) {
        const Vector3d n = (c2 - c1).normalized(); // from core 1 toward core 2
        r.distance = d_core - s1.margin - s2.margin;
        r.p1 = c1 + s1.margin * n;
        r.p2 = c2 - s2.margin * n;
        return r;
    }
    const auto axis = [](const Convex &s) { return Vector3d(s.T_W_S.linear().col(2)); };
    const bool seg1 = is(s1, fcl::GEOM_CAPSULE), seg2 = is(s2, fcl::GEOM_CAPSULE);
    Vector3d c = 0.5 * (c1 + c2), n = Vector3d::UnitZ();
    if (!seg1) {
        c = s1.T_W_S.translation(); // a point core: the contact is the point itself
    } else if (!seg2) {
        c = s2.T_W_S.translation();
    }
    if (seg1 && seg2) {
        const Vector3d k = axis(s1).cross(axis(s2));
        n = (k.norm() > 1e-9) ? Vector3d(k.normalized()) : axis(s1).unitOrthogonal();
    } else if (seg1 || seg2) {
        n = axis(seg1 ? s1 : s2).unitOrthogonal();
    }
    r.distance = -(s1.margin + s2.margin);
    r.p1 = c + s1.margin * n;
    r.p2 = c - s2.margin * n;
    return r;
}

// Case 3: a sphere overlapping a cylinder (either order): FCL's closed form (collide with
// contacts: depth = nearest face distance + radius when the centre is inside, radius -
// distance otherwise; normal from shape 1 into shape 2, the contact point midway between the
// deepest points).
ShapeDistance sphere_in_cylinder(const Convex &s1, const Convex &s2)
{
    const fcl::CollisionRequestd request(1u, true);
    fcl::CollisionResultd result;
    fcl::collide(s1.shape.get(), s1.T_W_S, s2.shape.get(), s2.T_W_S, request, result);
    ShapeDistance r;
    if (result.numContacts() == 0u) { // touching within rounding
        r.p1 = r.p2 = 0.5 * (s1.center_W + s2.center_W);
        return r;
    }
    const fcl::Contactd &c = result.getContact(0);
    r.distance = -c.penetration_depth;
    r.p1 = c.pos + 0.5 * c.penetration_depth * c.normal;
    r.p2 = c.pos - 0.5 * c.penetration_depth * c.normal;
    return r;
}

// Case 4: a capsule overlapping a cylinder (either order). Its segment is handed to FCL as
// a capsule of radius kEpaTolerance (FCL's GJK asserts on a segment of radius 0 touching a
// cylinder, measured).
//   a. The segment apart from the cylinder: d = d_core - margin (a shallow overlap).
//   b. The segment missing the cylinder shrunk by 2 kEpaTolerance (radius and each cap): it
//      is at most 2 sqrt(2) kEpaTolerance inside (the cylinder's support exceeds the shrunk
//      one's by at most sqrt(2) 2 kEpaTolerance), d = -margin within that; this keeps
//      touching configurations away from FCL's EPA, where it has failed assertions (measured).
//   c. Deeper: FCL's signed distance of the full shapes (GJK + EPA).
ShapeDistance capsule_in_cylinder(const Convex &s1, const Convex &s2)
{
    const bool cyl_first = is(s1, fcl::GEOM_CYLINDER);
    const Convex &cyl = cyl_first ? s1 : s2, &cap = cyl_first ? s2 : s1;
    const auto &gc = static_cast<const fcl::Cylinderd &>(*cyl.shape);
    const auto &gs = static_cast<const fcl::Capsuled &>(*cap.shape);
    const Convex::Geometry thin = std::make_shared<const fcl::Capsuled>(kEpaTolerance, gs.lz);
    const auto witnesses = [&](const Vector3d &p_cyl, const Vector3d &p_cap, ShapeDistance *r) {
        r->p1 = cyl_first ? p_cyl : p_cap;
        r->p2 = cyl_first ? p_cap : p_cyl;
    };
    Vector3d on_cyl, on_thin;
    ShapeDistance r;
    const double d_thin = fcl_distance(cyl.shape, cyl.T_W_S, thin, cap.T_W_S, false, &on_cyl, &on_thin);
    if (d_thin > 0.0) {
        const Vector3d n = (on_thin - on_cyl).normalized(); // from the cylinder toward the segment
        r.distance = d_thin + kEpaTolerance - cap.margin;
        witnesses(on_cyl, on_thin + (kEpaTolerance - cap.margin) * n, &r);
        return r;
    }
    const Convex::Geometry shrunk =
        std::make_shared<const fcl::Cylinderd>(gc.radius - 2.0 * kEpaTolerance, gc.lz - 4.0 * kEpaTolerance);
    Vector3d on_shrunk;
    if (fcl_distance(shrunk, cyl.T_W_S, thin, cap.T_W_S, false, &on_shrunk, &on_thin) > 0.0) {
        const Vector3d n = (on_thin - on_shrunk).normalized(); // out of the cylinder
        const Vector3d p_cyl = on_shrunk + 2.0 * kEpaTolerance * n;
        r.distance = -cap.margin;
        witnesses(p_cyl, p_cyl - cap.margin * n, &r);
        return r;
    }
    r.used_epa = true;
    try {
        r.distance = std::min(fcl_distance(s1.shape, s1.T_W_S, s2.shape, s2.T_W_S, true, &r.p1, &r.p2), 0.0);
    } catch (const std::exception &) {
        r.epa_failed = true;
        r.distance = -cap.margin;
        r.p1 = r.p2 = cap.center_W;
    }
    return r;
}

} // namespace

Convex Convex::sphere(const Vector3d &c, double r)
{
    Convex s;
    s.shape = std::make_shared<const fcl::Sphered>(r);
    s.core = std::make_shared<const fcl::Sphered>(0.0);
    s.T_W_S = at(c);
    s.margin = r;
    s.center_W = c;
    s.bound_radius = r;
    return s;
}

Convex Convex::capsule(const Vector3d &a, const Vector3d &b, double r)
{
    const double length = (b - a).norm();
    if (!(length > 0.0)) {
        return sphere(a, r);
    }
    Convex s;
    s.shape = std::make_shared<const fcl::Capsuled>(r, length);
    s.core = std::make_shared<const fcl::Capsuled>(0.0, length);
    s.T_W_S = at(0.5 * (a + b));
    s.T_W_S.linear() = Eigen::Quaterniond::FromTwoVectors(Vector3d::UnitZ(), b - a).toRotationMatrix();
    s.margin = r;
    s.center_W = 0.5 * (a + b);
    s.bound_radius = 0.5 * length + r;
    return s;
}

Convex Convex::cylinder(const Isometry3d &T, double r, double length)
{
    Convex s;
    s.shape = s.core = std::make_shared<const fcl::Cylinderd>(r, length);
    s.T_W_S = T;
    s.center_W = T.translation();
    s.bound_radius = std::hypot(r, 0.5 * length);
    return s;
}

ShapeDistance shape_distance(const Convex &s1, const Convex &s2)
{
    // Case 1: apart. FCL's closed forms (sphere-sphere, sphere-capsule, sphere-cylinder,
    // capsule-capsule) or its GJK (capsule-cylinder) on the full shapes.
    ShapeDistance r;
    const double d = fcl_distance(s1.shape, s1.T_W_S, s2.shape, s2.T_W_S, false, &r.p1, &r.p2);
    if (d > 0.0) {
        r.distance = d;
        return r;
    }
    if (!is(s1, fcl::GEOM_CYLINDER) && !is(s2, fcl::GEOM_CYLINDER)) {
        return flat_cores_overlapping(s1, s2);
    }
    if (is(s1, fcl::GEOM_SPHERE) || is(s2, fcl::GEOM_SPHERE)) {
        return sphere_in_cylinder(s1, s2);
    }
    return capsule_in_cylinder(s1, s2);
}

void min_robot_human(const std::vector<std::vector<Convex>> &robot, const std::vector<Convex> &human, double none,
                     TruthResult *out)
{
    *out = TruthResult();
    out->min_distance = none;
    out->link_min.assign(robot.size(), none);
    if (human.empty()) {
        return;
    }
    struct Pair {
        double lower; // [m] bounding-sphere lower bound of the pair's distance
        int shape, part;
    };
    std::vector<Pair> pairs;
    for (size_t l = 0; l < robot.size(); l++) {
        pairs.clear();
        for (size_t s = 0; s < robot[l].size(); s++) {
            for (size_t h = 0; h < human.size(); h++) {
                const Convex &a = robot[l][s], &b = human[h];
                pairs.push_back({(a.center_W - b.center_W).norm() - a.bound_radius - b.bound_radius, static_cast<int>(s),
                                 static_cast<int>(h)});
            }
        }
        std::sort(pairs.begin(), pairs.end(), [](const Pair &x, const Pair &y) {
            return x.lower < y.lower || (x.lower == y.lower && (x.shape < y.shape || (x.shape == y.shape && x.part < y.part)));
        });
        double best = none;
        for (const Pair &p : pairs) {
            if (p.lower >= best) {
                break; // sorted: no later pair can be closer
            }
            const ShapeDistance d = shape_distance(robot[l][static_cast<size_t>(p.shape)], human[static_cast<size_t>(p.part)]);
            out->pairs_evaluated++;
            if (d.distance < best) {
                best = d.distance;
                if (best < out->min_distance) {
                    out->min_distance = best;
                    out->p_W_robot = d.p1;
                    out->p_W_human = d.p2;
                    out->link = static_cast<int>(l);
                    out->shape = p.shape;
                    out->part = p.part;
                }
            }
        }
        out->link_min[l] = best;
    }
}

} // namespace hostsim

// hostsim/truth_distance.h - the true signed distance between the robot's collision
// geometry and the mannequin (SIM_TRUTH), computed by FCL (the Flexible Collision Library,
// Debian libfcl-dev, on libccd).
//
// A Convex is one primitive in the world frame W: sphere, capsule (segment + radius) or
// cylinder. Spheres and capsules are sphere-swept: a CORE (a point, a segment) plus a margin
// (the radius); a cylinder is its own core with margin 0. (No boxes: FCL 0.7's signed
// distance does not terminate when a sphere centre or a segment end lies on a box corner,
// measured; the URDF loader refuses box collision geometry.)
//
// shape_distance(s1, s2), every case FCL's:
//   1. Apart: FCL's distance of the full shapes (its closed forms for sphere-sphere,
//      sphere-capsule, sphere-cylinder and capsule-capsule, exact; its own GJK (GST_INDEP)
//      for capsule-cylinder, tolerance kGjkTolerance) and its nearest points.
//   2. Two sphere-swept shapes overlapping: their cores' distance (FCL's closed forms), d =
//      d_core - margin1 - margin2, exact; cores touching: d = -(margin1 + margin2) exactly
//      (the Minkowski difference of points and segments has no interior), along a normal of
//      the cores' span. (FCL's EPA does not terminate on two concentric spheres.)
//   3. A sphere overlapping a cylinder: FCL's closed form (collide with contacts), exact.
//   4. A capsule overlapping a cylinder: segment apart -> d = d_core - margin; segment within
//      about 3 kEpaTolerance inside -> d = -margin; deeper -> FCL's signed distance (GJK +
//      EPA, tolerance kEpaTolerance), within about kEpaTolerance. If FCL throws, d = -margin,
//      which the true signed distance does not exceed; epa_failed is set.
// min_robot_human(): every (robot shape, human part) pair, culled by bounding spheres
// against the running per-link minimum, so the result equals the brute-force minimum.
#ifndef HOSTSIM_TRUTH_DISTANCE_H
#define HOSTSIM_TRUTH_DISTANCE_H

#include <Eigen/Geometry>
#include <memory>
#include <vector>

namespace fcl {
template <typename S> class CollisionGeometry;
}

namespace hostsim {

// [m] core separation at or below which two sphere-swept cores are taken as touching.
constexpr double kCoreTouch = 1e-9;
// [m] FCL's GJK tolerance for the distance of separated shapes.
constexpr double kGjkTolerance = 1e-12;
// [m] FCL's GJK/EPA tolerance for a segment deep in a cylinder, and the radius its segment is
// given. FCL 0.7's EPA asserts (aborts) on curved shapes at tighter tolerances (seeded random
// pairs of spheres, capsules, cylinders and boxes: 1e-7: 6 of 50 batches of 200 aborted;
// 1e-6: none of 500).
constexpr double kEpaTolerance = 1e-6;

struct Convex {
    using Geometry = std::shared_ptr<const fcl::CollisionGeometry<double>>;
    Geometry shape;                                       // the full shape, in its frame S
    Geometry core;                                        // the shape minus its margin, frame S
    Eigen::Isometry3d T_W_S = Eigen::Isometry3d::Identity(); // pose of S in W (FCL: capsule and
                                                             // cylinder along z, centred)
    double margin = 0.0;                                  // [m] swept-sphere radius (0: cylinder)
    Eigen::Vector3d center_W = Eigen::Vector3d::Zero();   // [m] a point inside the shape (W)
    double bound_radius = 0.0;                            // [m] sphere about center_W holding the shape

    static Convex sphere(const Eigen::Vector3d &c, double r);
    // Capsule: the segment a-b [m, W] swept by r; a == b gives the sphere.
    static Convex capsule(const Eigen::Vector3d &a, const Eigen::Vector3d &b, double r);
    // Cylinder of radius r and length `length` along the z axis of pose T (URDF and ODE).
    static Convex cylinder(const Eigen::Isometry3d &T, double r, double length);
};

struct ShapeDistance {
    double distance = 0.0;                        // [m] signed: < 0 = penetration depth
    Eigen::Vector3d p1 = Eigen::Vector3d::Zero(); // [m] witness on shape 1 (W)
    Eigen::Vector3d p2 = Eigen::Vector3d::Zero(); // [m] witness on shape 2 (W)
    bool used_epa = false;                        // case 4: FCL's signed distance (GJK + EPA)
    bool epa_failed = false;                      // FCL threw: distance = -(margin1 + margin2)
};

ShapeDistance shape_distance(const Convex &s1, const Convex &s2);

struct TruthResult {
    double min_distance = 0.0;                         // [m] signed global minimum
    Eigen::Vector3d p_W_robot = Eigen::Vector3d::Zero(); // [m] witness on the robot
    Eigen::Vector3d p_W_human = Eigen::Vector3d::Zero(); // [m] witness on the person
    int link = -1;                                     // robot link of the minimum
    int shape = -1;                                    // shape index within that link
    int part = -1;                                     // human part of the minimum
    std::vector<double> link_min;                      // [m] per-link minimum (signed)
    int pairs_evaluated = 0;                           // [-] exact distance evaluations
};

// robot[l] = the shapes of link l (world frame), human = the parts (world frame). With no
// human part every distance is `none` [m].
void min_robot_human(const std::vector<std::vector<Convex>> &robot, const std::vector<Convex> &human,
                     double none, TruthResult *out);

} // namespace hostsim

#endif // HOSTSIM_TRUTH_DISTANCE_H

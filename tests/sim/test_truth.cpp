// tests/sim/test_truth.cpp - the ground-truth distance (hostsim/truth_distance.cpp on FCL)
// against closed forms (sphere-sphere, capsule-capsule, cylinder-sphere/capsule; penetration:
// crossing, concentric and collinear sphere-swept shapes and a sphere in a cylinder exactly,
// a capsule in a cylinder through FCL's EPA within kEpaTolerance), against independent references on
// seeded random cases (segment-segment and point-cylinder distances by nested ternary search
// of a convex function), and the culled robot-vs-person minimum against brute force.
#include <cmath>

#include "hostsim/truth_distance.h"

#include "test_support.h" // last: cmocka defines macros (fail) that clash with <ios>

using namespace hostsim;
using Eigen::Isometry3d;
using Eigen::Vector3d;

namespace {

void expect_vec(const Vector3d &a, const Vector3d &b, double tol)
{
    if (!((a - b).norm() <= tol)) {
        fail_msg("(%.9f %.9f %.9f) vs (%.9f %.9f %.9f): |diff| %.3g > %.3g", a.x(), a.y(), a.z(), b.x(), b.y(), b.z(),
                 (a - b).norm(), tol);
    }
}

Isometry3d pose(const Vector3d &p, const Eigen::AngleAxisd &r = Eigen::AngleAxisd(0.0, Vector3d::UnitZ()))
{
    Isometry3d T = Isometry3d::Identity();
    T.linear() = r.toRotationMatrix();
    T.translation() = p;
    return T;
}

Vector3d rand_point(test_rng_t *rng, double lo, double hi)
{
    return Vector3d(test_rng_uniform(rng, lo, hi), test_rng_uniform(rng, lo, hi), test_rng_uniform(rng, lo, hi));
}

void test_sphere_sphere_distance_and_witnesses(void **)
{
    const ShapeDistance d = shape_distance(Convex::sphere(Vector3d(0, 0, 0), 0.1), Convex::sphere(Vector3d(1, 0, 0), 0.2));
    assert_close(d.distance, 0.7, 1e-12);
    expect_vec(d.p1, Vector3d(0.1, 0, 0), 1e-12);
    expect_vec(d.p2, Vector3d(0.8, 0, 0), 1e-12);
    // Overlap shallower than the radii: exact from the cores, no EPA.
    const ShapeDistance o = shape_distance(Convex::sphere(Vector3d(0, 0, 0), 0.1), Convex::sphere(Vector3d(0, 0.25, 0), 0.2));
    assert_close(o.distance, -0.05, 1e-12);
    assert_false(o.used_epa);
}

void test_capsule_capsule_parallel_crossing_and_end_to_end(void **)
{
    // Parallel, side by side: 0.5 between axes - 0.05 - 0.1.
    ShapeDistance d = shape_distance(Convex::capsule(Vector3d(0, 0, 0), Vector3d(0, 0, 1), 0.05),
                                     Convex::capsule(Vector3d(0.5, 0, 0.2), Vector3d(0.5, 0, 0.8), 0.1));
    assert_close(d.distance, 0.35, 1e-12);
    assert_close(d.p1.x(), 0.05, 1e-12);
    assert_close(d.p2.x(), 0.4, 1e-12);
    // Skew, crossing above each other at x = 0.3: 0.5 - 0.15.
    d = shape_distance(Convex::capsule(Vector3d(-1, 0, 0), Vector3d(1, 0, 0), 0.05),
                       Convex::capsule(Vector3d(0.3, -1, 0.5), Vector3d(0.3, 1, 0.5), 0.1));
    assert_close(d.distance, 0.35, 1e-12);
    expect_vec(d.p1, Vector3d(0.3, 0, 0.05), 1e-12);
    expect_vec(d.p2, Vector3d(0.3, 0, 0.4), 1e-12);
    // End to end: (1,0,0) to (2,0,1), sqrt(2) - 0.05 - 0.1.
    d = shape_distance(Convex::capsule(Vector3d(0, 0, 0), Vector3d(1, 0, 0), 0.05),
                       Convex::capsule(Vector3d(2, 0, 1), Vector3d(3, 0, 1), 0.1));
    assert_close(d.distance, std::sqrt(2.0) - 0.15, 1e-12);
}

void test_cylinder_against_sphere_on_cap_side_and_rim(void **)
{
    // Cylinder r 0.2, length 1 along z at the origin.
    const Convex cyl = Convex::cylinder(pose(Vector3d::Zero()), 0.2, 1.0);
    assert_close(shape_distance(cyl, Convex::sphere(Vector3d(0, 0, 1), 0.1)).distance, 0.4, 1e-9);   // over the cap
    assert_close(shape_distance(cyl, Convex::sphere(Vector3d(1, 0, 0), 0.1)).distance, 0.7, 1e-9);   // beside
    const ShapeDistance rim = shape_distance(cyl, Convex::sphere(Vector3d(0, 1, 1), 0.1));           // off the rim
    assert_close(rim.distance, std::hypot(0.8, 0.5) - 0.1, 1e-9);
    expect_vec(rim.p1, Vector3d(0, 0.2, 0.5), 1e-6);
    // The same, with the cylinder turned 90 deg about x (axis along -y) and moved.
    const Convex turned = Convex::cylinder(pose(Vector3d(1, 2, 3), Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitX())), 0.2, 1.0);
    assert_close(shape_distance(turned, Convex::sphere(Vector3d(1, 1, 3), 0.1)).distance, 0.4, 1e-9);
    // A capsule parallel to the axis: 0.6 - 0.2 - 0.05.
    assert_close(shape_distance(cyl, Convex::capsule(Vector3d(0.6, 0, -0.2), Vector3d(0.6, 0, 0.2), 0.05)).distance, 0.35,
                 1e-9);
}

void test_penetrating_sphere_swept_shapes_are_exact_without_epa(void **)
{
    // Two crossing capsules whose axes intersect (x and y axes): depth = r1 + r2, separating
    // along the normal of their plane (z).
    const ShapeDistance c = shape_distance(Convex::capsule(Vector3d(-1, 0, 0), Vector3d(1, 0, 0), 0.05),
                                           Convex::capsule(Vector3d(0, -1, 0), Vector3d(0, 1, 0), 0.1));
    assert_false(c.used_epa);
    assert_close(c.distance, -0.15, 1e-12);
    assert_close(std::fabs(c.p1.z() - c.p2.z()), 0.15, 1e-12);
    expect_vec(Vector3d(c.p1.x(), c.p1.y(), 0), Vector3d::Zero(), 1e-12);
    // Concentric spheres (FCL's EPA does not terminate on these): r1 + r2.
    const ShapeDistance s = shape_distance(Convex::sphere(Vector3d(1, 2, 3), 0.1), Convex::sphere(Vector3d(1, 2, 3), 0.05));
    assert_false(s.used_epa);
    assert_close(s.distance, -0.15, 1e-12);
    assert_close((s.p1 - s.p2).norm(), 0.15, 1e-12);
    // A sphere centred on a capsule's axis, and two collinear overlapping capsules.
    assert_close(shape_distance(Convex::capsule(Vector3d(0, 0, -0.5), Vector3d(0, 0, 0.5), 0.05),
                                Convex::sphere(Vector3d(0, 0, 0.2), 0.07)).distance, -0.12, 1e-12);
    assert_close(shape_distance(Convex::capsule(Vector3d(0, 0, -0.5), Vector3d(0, 0, 0.5), 0.05),
                                Convex::capsule(Vector3d(0, 0, 0.2), Vector3d(0, 0, 1.2), 0.05)).distance, -0.1, 1e-12);
    // Shallow sphere-capsule overlap: margins - core distance, witnesses on the surfaces.
    const ShapeDistance o = shape_distance(Convex::sphere(Vector3d(0.1, 0, 0.3), 0.05),
                                           Convex::capsule(Vector3d(0, 0, 0), Vector3d(0, 0, 1), 0.08));
    assert_false(o.used_epa);
    assert_close(o.distance, 0.1 - 0.13, 1e-12);
    expect_vec(o.p1, Vector3d(0.05, 0, 0.3), 1e-12);
    expect_vec(o.p2, Vector3d(0.08, 0, 0.3), 1e-12);
}

void test_deep_penetration_into_a_cylinder_gives_the_depth(void **)
{
    const Convex cyl = Convex::cylinder(pose(Vector3d::Zero()), 0.2, 1.0);
    // Sphere centre inside the cylinder, 0.05 below the top cap: depth 0.05 + 0.1 (out through
    // the cap), FCL's closed form.
    const ShapeDistance d = shape_distance(cyl, Convex::sphere(Vector3d(0, 0, 0.45), 0.1));
    assert_false(d.used_epa);
    assert_close(d.distance, -0.15, 1e-12);
    expect_vec(d.p1, Vector3d(0, 0, 0.5), 1e-12);  // the cylinder's deepest point in the sphere
    expect_vec(d.p2, Vector3d(0, 0, 0.35), 1e-12); // the sphere's deepest point, below the cap
    // Sphere centre exactly on the rim (the cores touch): depth = the sphere's radius.
    assert_close(shape_distance(cyl, Convex::sphere(Vector3d(0.2, 0, 0.5), 0.05)).distance, -0.05, 1e-12);
    // A capsule through the cylinder along x at z = 0.35 (FCL's GJK + EPA): out through the
    // cap 0.15 + 0.05, sideways 0.2 + 0.05; either order of the shapes.
    const Convex through = Convex::capsule(Vector3d(-1, 0, 0.35), Vector3d(1, 0, 0.35), 0.05);
    const ShapeDistance t = shape_distance(cyl, through);
    assert_true(t.used_epa);
    assert_false(t.epa_failed);
    assert_close(t.distance, -0.2, kEpaTolerance);
    assert_close((t.p1 - t.p2).norm(), 0.2, kEpaTolerance); // separating translation
    assert_close(shape_distance(through, cyl).distance, -0.2, kEpaTolerance);
    // A capsule whose axis only touches the cylinder (an end on the barrel, on the rim, along
    // the cap): the depth is its radius, without EPA (where FCL's EPA has failed assertions);
    // FCL's GJK converges only to within about kEpaTolerance at a touching rim.
    const Convex touching[] = {Convex::capsule(Vector3d(0.2, 0, 0), Vector3d(0.5, 0.3, 0.15), 0.05),
                               Convex::capsule(Vector3d(0.4, 0, 0.8), Vector3d(0, 0.2, 0.5), 0.04),
                               Convex::capsule(Vector3d(-0.1, 0, 0.5), Vector3d(0.1, 0, 0.5), 0.03)};
    const double radius[] = {0.05, 0.04, 0.03};
    for (int k = 0; k < 3; k++) {
        const ShapeDistance e = shape_distance(touching[k], cyl);
        assert_false(e.used_epa);
        assert_close(e.distance, -radius[k], kEpaTolerance);
    }
}

// Seeded: sphere centres inside a cylinder, depth = nearest face distance + radius (FCL's
// closed form, exact); capsules parallel to the axis inside it, depth = min(r - rho,
// h/2 - z_min, h/2 + z_max) + radius (FCL's EPA, within kEpaTolerance).
void test_random_deep_penetrations_match_the_nearest_face_depth(void **)
{
    test_rng_t rng;
    test_rng_seed(&rng, 31337u);
    double worst_sphere = 0.0, worst_capsule = 0.0;
    for (int n = 0; n < 200; n++) {
        const Vector3d axis = rand_point(&rng, -1, 1).normalized();
        const Isometry3d T = pose(rand_point(&rng, -0.5, 0.5), Eigen::AngleAxisd(test_rng_uniform(&rng, 0, M_PI), axis));
        const double r = 0.1, h = 0.3, rs = test_rng_uniform(&rng, 0.01, 0.05);
        const Convex cyl = Convex::cylinder(T, r, h);
        // A point well inside, in cylinder coordinates, and an axial segment from it.
        const Vector3d q(test_rng_uniform(&rng, -0.06, 0.06), test_rng_uniform(&rng, -0.06, 0.06),
                         test_rng_uniform(&rng, -0.12, 0.05));
        const double len = test_rng_uniform(&rng, 0.01, 0.07), rho = std::hypot(q.x(), q.y());
        const double face = std::min(r - rho, 0.5 * h - std::fabs(q.z()));
        const ShapeDistance ds = shape_distance(cyl, Convex::sphere(T * q, rs));
        const double es = std::fabs(ds.distance - -(face + rs));
        const double depth_c = std::min({r - rho, 0.5 * h - q.z(), 0.5 * h + q.z() + len}) + rs;
        const ShapeDistance dc = shape_distance(Convex::capsule(T * q, T * Vector3d(q + Vector3d(0, 0, len)), rs), cyl);
        const double ec = std::fabs(dc.distance - -depth_c);
        worst_sphere = std::max(worst_sphere, es);
        worst_capsule = std::max(worst_capsule, ec);
        if (es > 1e-12 || ec > kEpaTolerance || !dc.used_epa || dc.epa_failed) {
            fail_msg("case %d (seed 31337): sphere %.12f vs %.12f, capsule %.9f vs %.9f", n, ds.distance, -(face + rs),
                     dc.distance, -depth_c);
        }
    }
    print_message("deep penetration of a cylinder over 200 cases, worst error: sphere %.3g m, capsule %.3g m\n",
                  worst_sphere, worst_capsule);
}

// Reference: minimum over t in [0, 1] of a convex f(t) by ternary search.
template <class F> double min_convex(F f)
{
    double lo = 0.0, hi = 1.0;
    for (int i = 0; i < 100; i++) {
        const double m1 = lo + (hi - lo) / 3.0, m2 = hi - (hi - lo) / 3.0;
        (f(m1) < f(m2)) ? hi = m2 : lo = m1;
    }
    return f(0.5 * (lo + hi));
}

double ref_segment_segment(const Vector3d &a0, const Vector3d &a1, const Vector3d &b0, const Vector3d &b1)
{
    return min_convex([&](double s) {
        const Vector3d p = a0 + s * (a1 - a0);
        return min_convex([&](double t) { return (p - (b0 + t * (b1 - b0))).norm(); });
    });
}

double ref_point_cylinder(const Vector3d &p, const Isometry3d &T, double r, double len)
{
    const Vector3d q = T.inverse() * p;
    const double dr = std::max(std::hypot(q.x(), q.y()) - r, 0.0), dz = std::max(std::fabs(q.z()) - 0.5 * len, 0.0);
    return std::hypot(dr, dz);
}

// Seeded lattice configurations where FCL 0.7's GJK or EPA has failed its assertions or not
// terminated (a sphere centre or a segment end exactly on a cylinder's barrel, cap or rim, at
// lattice-aligned poses): every case must terminate, and a shape whose core only touches the
// cylinder (the segment reference distance to the solid is 0 at the end and > 0 inside the
// segment) overlaps by its radius.
void test_lattice_touching_configurations_terminate_with_the_radius_as_depth(void **)
{
    test_rng_t rng;
    test_rng_seed(&rng, 2024u);
    const auto lattice = [&rng](double step, int n) {
        return step * static_cast<double>(static_cast<int>(test_rng_uniform(&rng, -n, n + 1)));
    };
    int touching = 0, deeper = 0;
    double worst = 0.0;
    for (int k = 0; k < 1500; k++) {
        const double R = 0.1, H = 0.1, rs = 0.025 * (1 + k % 3);
        const Isometry3d T = pose(Vector3d(lattice(0.05, 4), lattice(0.05, 4), lattice(0.05, 4)),
                                  Eigen::AngleAxisd((k % 4) * M_PI / 2, (k % 8 < 4) ? Vector3d::UnitX() : Vector3d::UnitZ()));
        const double ang = M_PI / 4 * static_cast<double>(k % 8);
        Vector3d p;
        switch ((k / 8) % 3) {
        case 0: p = Vector3d(R * std::cos(ang), R * std::sin(ang), lattice(0.025, 3)); break;  // barrel
        case 1: p = Vector3d(lattice(0.025, 2), lattice(0.025, 2), (k % 2) ? H : -H); break;   // cap
        default: p = Vector3d(R * std::cos(ang), R * std::sin(ang), (k % 2) ? H : -H); break; // rim
        }
        const Vector3d q = p + Vector3d(lattice(0.05, 6), lattice(0.05, 6), lattice(0.05, 6));
        const Convex cyl = Convex::cylinder(T, R, 2 * H);
        const ShapeDistance ds = shape_distance(Convex::sphere(T * p, rs), cyl);
        if (std::fabs(ds.distance + rs) > 1e-12) {
            fail_msg("case %d (seed 2024): sphere on the surface: %.12f, expected %.12f", k, ds.distance, -rs);
        }
        if ((q - p).norm() < 1e-9) {
            continue;
        }
        const ShapeDistance dc = shape_distance(cyl, Convex::capsule(T * p, T * q, rs));
        const double inside = min_convex([&](double t) { return ref_point_cylinder(p + (0.02 + 0.98 * t) * (q - p),
                                                                                    Isometry3d::Identity(), R, 2 * H); });
        if (inside > 1e-4) { // the segment leaves the cylinder at p: its core only touches
            touching++;
            worst = std::max(worst, std::fabs(dc.distance + rs));
            if (std::fabs(dc.distance + rs) > 3.0 * kEpaTolerance) {
                fail_msg("case %d (seed 2024): touching capsule: %.9f, expected %.9f", k, dc.distance, -rs);
            }
        } else {
            deeper++;
            if (!(dc.distance <= -rs + 3.0 * kEpaTolerance) || dc.epa_failed) {
                fail_msg("case %d (seed 2024): capsule into the cylinder: %.9f > %.9f", k, dc.distance, -rs);
            }
        }
    }
    print_message("lattice: %d touching capsules (worst %.3g m off the radius), %d going in\n", touching, worst, deeper);
    assert_true(touching > 200 && deeper > 200);
}

void test_random_capsule_pairs_match_the_segment_reference(void **)
{
    test_rng_t rng;
    test_rng_seed(&rng, 4242u);
    double worst = 0.0;
    for (int n = 0; n < 300; n++) {
        const Vector3d a0 = rand_point(&rng, -1, 1), a1 = rand_point(&rng, -1, 1);
        const Vector3d b0 = rand_point(&rng, -1, 1), b1 = rand_point(&rng, -1, 1);
        const double r1 = test_rng_uniform(&rng, 0.01, 0.1), r2 = test_rng_uniform(&rng, 0.01, 0.1);
        const double ref_core = ref_segment_segment(a0, a1, b0, b1);
        if (ref_core < 1e-3) {
            continue; // cores (nearly) crossing: not this test
        }
        const ShapeDistance d = shape_distance(Convex::capsule(a0, a1, r1), Convex::capsule(b0, b1, r2));
        const double err = std::fabs(d.distance - (ref_core - r1 - r2));
        // The witnesses are on the surfaces and as far apart as the distance says.
        const double wit = std::fabs((d.p1 - d.p2).norm() - std::fabs(d.distance));
        worst = std::max(worst, std::max(err, wit));
        if (err > 1e-8 || wit > 1e-8) {
            fail_msg("case %d (seed 4242): distance %.12f vs reference %.12f, witness gap %.3g", n, d.distance,
                     ref_core - r1 - r2, wit);
        }
    }
    print_message("capsule-capsule vs reference, worst error over 300 cases: %.3g m\n", worst);
}

void test_random_cylinder_pairs_match_the_point_cylinder_reference(void **)
{
    test_rng_t rng;
    test_rng_seed(&rng, 777u);
    double worst = 0.0;
    for (int n = 0; n < 200; n++) {
        const Vector3d axis = rand_point(&rng, -1, 1).normalized();
        const Isometry3d T = pose(rand_point(&rng, -0.5, 0.5), Eigen::AngleAxisd(test_rng_uniform(&rng, 0, M_PI), axis));
        const double r = test_rng_uniform(&rng, 0.03, 0.12), len = test_rng_uniform(&rng, 0.05, 0.4);
        const Convex cyl = Convex::cylinder(T, r, len);
        const Vector3d p = rand_point(&rng, -1, 1), p2 = rand_point(&rng, -1, 1);
        const double rs = test_rng_uniform(&rng, 0.01, 0.1);
        const double ref_s = ref_point_cylinder(p, T, r, len);
        const double ref_c = min_convex([&](double t) { return ref_point_cylinder(p + t * (p2 - p), T, r, len); });
        if (ref_s < 1e-3 || ref_c < 1e-3) {
            continue;
        }
        const double es = std::fabs(shape_distance(cyl, Convex::sphere(p, rs)).distance - (ref_s - rs));
        const double ec = std::fabs(shape_distance(cyl, Convex::capsule(p, p2, rs)).distance - (ref_c - rs));
        worst = std::max(worst, std::max(es, ec));
        if (es > 1e-9 || ec > 1e-9) {
            fail_msg("case %d (seed 777): sphere error %.3g, capsule error %.3g", n, es, ec);
        }
    }
    print_message("cylinder-sphere/capsule vs reference, worst error over 200 cases: %.3g m\n", worst);
}

void test_the_culled_minimum_equals_brute_force(void **)
{
    test_rng_t rng;
    test_rng_seed(&rng, 99u);
    for (int n = 0; n < 50; n++) {
        std::vector<std::vector<Convex>> robot(4);
        for (auto &link : robot) {
            link.push_back(Convex::sphere(rand_point(&rng, -0.5, 0.5), 0.08));
            link.push_back(Convex::cylinder(pose(rand_point(&rng, -0.5, 0.5),
                                                 Eigen::AngleAxisd(test_rng_uniform(&rng, 0, 3), rand_point(&rng, -1, 1).normalized())),
                                            0.07, 0.2));
        }
        std::vector<Convex> human;
        for (int p = 0; p < 5; p++) {
            const Vector3d a = rand_point(&rng, -0.3, 1.5);
            human.push_back(Convex::capsule(a, a + rand_point(&rng, -0.3, 0.3), 0.05));
        }
        human.push_back(Convex::sphere(rand_point(&rng, -0.3, 1.5), 0.1));
        TruthResult t;
        min_robot_human(robot, human, 1e9, &t);
        double brute = 1e9;
        for (size_t l = 0; l < robot.size(); l++) {
            double link_min = 1e9;
            for (const Convex &s : robot[l]) {
                for (const Convex &h : human) {
                    link_min = std::min(link_min, shape_distance(s, h).distance);
                }
            }
            assert_close(t.link_min[l], link_min, 1e-12);
            brute = std::min(brute, link_min);
        }
        assert_close(t.min_distance, brute, 1e-12);
        const ShapeDistance at = shape_distance(robot[static_cast<size_t>(t.link)][static_cast<size_t>(t.shape)],
                                                human[static_cast<size_t>(t.part)]);
        assert_close(at.distance, t.min_distance, 1e-12);
        assert_true(t.pairs_evaluated <= 48);
    }
    TruthResult none;
    min_robot_human(std::vector<std::vector<Convex>>(3), {}, 1e9, &none);
    assert_true(none.min_distance == 1e9 && none.link == -1 && none.link_min.size() == 3u);
}

} // namespace

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sphere_sphere_distance_and_witnesses),
        cmocka_unit_test(test_capsule_capsule_parallel_crossing_and_end_to_end),
        cmocka_unit_test(test_cylinder_against_sphere_on_cap_side_and_rim),
        cmocka_unit_test(test_penetrating_sphere_swept_shapes_are_exact_without_epa),
        cmocka_unit_test(test_deep_penetration_into_a_cylinder_gives_the_depth),
        cmocka_unit_test(test_random_deep_penetrations_match_the_nearest_face_depth),
        cmocka_unit_test(test_lattice_touching_configurations_terminate_with_the_radius_as_depth),
        cmocka_unit_test(test_random_capsule_pairs_match_the_segment_reference),
        cmocka_unit_test(test_random_cylinder_pairs_match_the_point_cylinder_reference),
        cmocka_unit_test(test_the_culled_minimum_equals_brute_force),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

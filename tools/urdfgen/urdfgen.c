/*
 * urdfgen - write the generated files of the repository from the firmware's own constants
 * (stdout); make urdf writes all three, make test fails when one is stale:
 *
 *   build/bin/urdfgen > data/panda.urdf                 the robot for hostsim (this file)
 *   build/bin/urdfgen --python > tools/panda_facts.py   the robot's and the firmware's facts for
 *                                                       the Python tools (gen_python.c)
 *   build/bin/urdfgen --channels > tools/hrc_channels.py   the LCM channel names (gen_python.c)
 *
 * Nothing in the URDF is typed by hand: joint origins come from the modified-DH table
 * (PANDA_MDH, PANDA_D_FLANGE), limits from PANDA_JOINT_LIMITS, collision and visual geometry
 * from the capsule envelope PANDA_LINK_CAPSULES (each capsule = a cylinder plus two end
 * spheres, URDF having no capsule), masses from PANDA_LINK_MASS_KG. Inertia tensors are a
 * documented approximation: a solid cylinder of each link's main capsule (panda_geometry.h).
 *
 * Modified DH A_i = Rx(alpha) Tx(a) Rz(q) Tz(d) = [Rx(alpha), (a, -sin(alpha) d, cos(alpha) d)] Rz(q),
 * so joint i's URDF origin is xyz = (a, -sin(alpha) d, cos(alpha) d), rpy = (alpha, 0, 0),
 * axis z, and the child link frame is the DH frame L_i.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gen.h"
#include "panda_geometry.h"
#include "panda_model.h"

/* Franka's published joint torque limits [N m] (datasheet), for the URDF effort field. */
static const double TAU_MAX_NM[PANDA_NUM_JOINTS] = {87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0};

static const char *link_name(unsigned i)
{
    static const char *names[PANDA_NUM_LINKS] = {"panda_link0", "panda_link1", "panda_link2",
                                                 "panda_link3", "panda_link4", "panda_link5",
                                                 "panda_link6", "panda_link7"};
    return names[i];
}

/* rpy (URDF: R = Rz(yaw) Ry(pitch) Rx(roll)) that turns z onto the unit vector u. */
static void rpy_of_z_to(const double u[3], double rpy[3])
{
    rpy[0] = 0.0;
    rpy[1] = acos(fmax(-1.0, fmin(1.0, u[2])));
    rpy[2] = atan2(u[1], u[0]);
}

static void capsule_axis(const panda_capsule_t *c, double mid[3], double u[3], double *len)
{
    double d[3];
    for (int k = 0; k < 3; k++) {
        mid[k] = 0.5 * ((double)c->a_L.v[k] + (double)c->b_L.v[k]);
        d[k] = (double)c->b_L.v[k] - (double)c->a_L.v[k];
    }
    *len = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    for (int k = 0; k < 3; k++) {
        u[k] = (*len > 0.0) ? d[k] / *len : ((k == 2) ? 1.0 : 0.0);
    }
}

static void print_geometry(const char *tag, const panda_capsule_t *c)
{
    double mid[3], u[3], len, rpy[3];
    capsule_axis(c, mid, u, &len);
    rpy_of_z_to(u, rpy);
    const double r = (double)c->radius;
    printf("    <%s>\n      <origin xyz=\"%s %s %s\" rpy=\"%s %s %s\"/>\n"
           "      <geometry><cylinder radius=\"%s\" length=\"%s\"/></geometry>\n    </%s>\n",
           tag, num(mid[0]), num(mid[1]), num(mid[2]), num(rpy[0]), num(rpy[1]), num(rpy[2]), num(r),
           num(len), tag);
    for (int e = 0; e < 2; e++) {
        const fw_vec3_t *p = (e == 0) ? &c->a_L : &c->b_L;
        printf("    <%s>\n      <origin xyz=\"%s %s %s\" rpy=\"0 0 0\"/>\n"
               "      <geometry><sphere radius=\"%s\"/></geometry>\n    </%s>\n",
               tag, num((double)p->v[0]), num((double)p->v[1]), num((double)p->v[2]), num(r), tag);
    }
}

/* Solid cylinder of mass m, radius r, length L along unit u, about its centre, in the link
 * frame: I = I_perp (E - u u^T) + I_axis u u^T, I_axis = m r^2 / 2, I_perp = m (3 r^2 + L^2) / 12. */
static void print_inertial(unsigned link, const panda_capsule_t *main_capsule)
{
    double mid[3], u[3], len;
    capsule_axis(main_capsule, mid, u, &len);
    const double m = (double)PANDA_LINK_MASS_KG[link];
    const double r = (double)main_capsule->radius;
    const double i_axis = 0.5 * m * r * r;
    const double i_perp = m * (3.0 * r * r + len * len) / 12.0;
    double I[3][3];
    for (int a = 0; a < 3; a++) {
        for (int b = 0; b < 3; b++) {
            I[a][b] = i_perp * (((a == b) ? 1.0 : 0.0) - u[a] * u[b]) + i_axis * u[a] * u[b];
        }
    }
    printf("    <inertial>\n      <origin xyz=\"%s %s %s\" rpy=\"0 0 0\"/>\n"
           "      <mass value=\"%s\"/>\n"
           "      <inertia ixx=\"%s\" ixy=\"%s\" ixz=\"%s\" iyy=\"%s\" iyz=\"%s\" izz=\"%s\"/>\n"
           "    </inertial>\n",
           num(mid[0]), num(mid[1]), num(mid[2]), num(m), num(I[0][0]), num(I[0][1]), num(I[0][2]),
           num(I[1][1]), num(I[1][2]), num(I[2][2]));
}

static void print_link(unsigned link)
{
    printf("  <link name=\"%s\">\n", link_name(link));
    const panda_capsule_t *main_capsule = NULL;
    for (unsigned c = 0; c < PANDA_NUM_LINK_CAPSULES; c++) {
        if (PANDA_LINK_CAPSULES[c].link == link && main_capsule == NULL) {
            main_capsule = &PANDA_LINK_CAPSULES[c];
        }
    }
    if (main_capsule != NULL) {
        print_inertial(link, main_capsule);
    }
    for (unsigned c = 0; c < PANDA_NUM_LINK_CAPSULES; c++) {
        if (PANDA_LINK_CAPSULES[c].link == link) {
            print_geometry("visual", &PANDA_LINK_CAPSULES[c]);
            print_geometry("collision", &PANDA_LINK_CAPSULES[c]);
        }
    }
    printf("  </link>\n");
}

static void print_urdf(void)
{
    printf("<?xml version=\"1.0\"?>\n"
           "<!-- GENERATED by tools/urdfgen from firmware/kin (panda_model.c, panda_geometry.c).\n"
           "     Do not edit: run `make urdf`. Modified-DH link frames; collision geometry is the\n"
           "     capsule envelope (cylinder + end spheres); inertia tensors approximate each link\n"
           "     as a solid cylinder of its main capsule; masses: Gaz et al., IEEE RA-L 2019. -->\n"
           "<robot name=\"panda\">\n");
    for (unsigned link = 0; link < PANDA_NUM_LINKS; link++) {
        print_link(link);
    }
    printf("  <link name=\"panda_flange\"/>\n");
    for (unsigned i = 0; i < PANDA_NUM_JOINTS; i++) {
        const panda_mdh_t *dh = &PANDA_MDH[i];
        const double a = (double)dh->a_prev, al = (double)dh->alpha_prev, d = (double)dh->d;
        const panda_joint_limit_t *L = &PANDA_JOINT_LIMITS[i];
        printf("  <joint name=\"panda_joint%u\" type=\"revolute\">\n"
               "    <parent link=\"%s\"/>\n    <child link=\"%s\"/>\n"
               "    <origin xyz=\"%s %s %s\" rpy=\"%s 0 0\"/>\n"
               "    <axis xyz=\"0 0 1\"/>\n"
               "    <limit lower=\"%s\" upper=\"%s\" velocity=\"%s\" effort=\"%s\"/>\n"
               "  </joint>\n",
               i + 1u, link_name(i), link_name(i + 1u), num(a), num(-sin(al) * d), num(cos(al) * d),
               num(al), num((double)L->q_min), num((double)L->q_max), num((double)L->dq_max),
               num(TAU_MAX_NM[i]));
    }
    printf("  <joint name=\"panda_flange_joint\" type=\"fixed\">\n"
           "    <parent link=\"panda_link7\"/>\n    <child link=\"panda_flange\"/>\n"
           "    <origin xyz=\"0 0 %s\" rpy=\"0 0 0\"/>\n  </joint>\n</robot>\n",
           num((double)PANDA_D_FLANGE));
}

int main(int argc, char **argv)
{
    if (argc == 1) {
        print_urdf();
    } else if ((argc == 2) && (strcmp(argv[1], "--python") == 0)) {
        print_python_facts();
    } else if ((argc == 2) && (strcmp(argv[1], "--channels") == 0)) {
        print_python_channels();
    } else {
        fprintf(stderr, "usage: urdfgen [--python | --channels]\n");
        return 2;
    }
    return 0;
}

/* gen_python.c - the Python tools' generated modules (gen.h): tools/panda_facts.py from the
 * firmware's tables and lists, tools/hrc_channels.py from lcmtypes/hrc_channels.h. */
#include <ctype.h>
#include <stdio.h>
#include <string.h>

#include "ctrl.h"
#include "gen.h"
#include "hrc_channels.h"
#include "panda_model.h"

#define PI 3.14159265358979323846

/* A Python float literal: whole numbers as "10.0", others as the shortest exact decimal. */
static const char *pynum(double x)
{
    static char ring[16][40];
    static unsigned next = 0;
    if ((x == (double)(long long)x) && (x > -1e15) && (x < 1e15)) {
        char *buf = ring[next++ % 16u];
        snprintf(buf, sizeof ring[0], "%.1f", x);
        return buf;
    }
    return num(x);
}

/* Separator before item i of a list printed `per_line` items a line, continuation indented. */
static const char *sep(unsigned i, unsigned per_line)
{
    return (i == 0u) ? "" : ((i % per_line == 0u) ? ",\n    " : ", ");
}

static void tuple(const char *name, const fw_real *v, size_t stride_reals, const char *comment)
{
    printf("%s = (", name);
    for (unsigned i = 0; i < PANDA_NUM_JOINTS; i++) {
        printf("%s%s", (i > 0u) ? ", " : "", pynum((double)v[i * stride_reals]));
    }
    printf(")  # %s\n", comment);
}

static void print_robot(void)
{
    const size_t lim = sizeof(panda_joint_limit_t) / sizeof(fw_real);
    printf("NUM_JOINTS = %u\n\n", PANDA_NUM_JOINTS);
    printf("# Franka's ready pose (PANDA_Q_READY)\n");
    tuple("Q_READY", PANDA_Q_READY, 1u, "[rad]");
    printf("\n# Franka's published joint limits (PANDA_JOINT_LIMITS, thesis Table 3.1)\n");
    tuple("Q_MIN", &PANDA_JOINT_LIMITS[0].q_min, lim, "[rad]");
    tuple("Q_MAX", &PANDA_JOINT_LIMITS[0].q_max, lim, "[rad]");
    tuple("DQ_MAX", &PANDA_JOINT_LIMITS[0].dq_max, lim, "[rad/s]");
    tuple("DDQ_MAX", &PANDA_JOINT_LIMITS[0].ddq_max, lim, "[rad/s^2]");
    tuple("DDDQ_MAX", &PANDA_JOINT_LIMITS[0].dddq_max, lim, "[rad/s^3]");
}

static void print_upper(const char *prefix, const char *name)
{
    printf("%s", prefix);
    for (const char *c = name; *c != '\0'; c++) {
        putchar(toupper((unsigned char)*c));
    }
}

static void print_lists(void)
{
    printf("\n# Supervisor modes (SAFETY_MODE_LIST): index = safety_mode_t = hrc.lcmt_fw_telemetry MODE_*\n");
    printf("MODES = (");
    for (unsigned m = 0; m < SAFETY_MODE_COUNT; m++) {
        printf("%s\"%s\"", (m > 0u) ? ", " : "", safety_mode_name((safety_mode_t)m));
    }
    printf(")\n");
    for (unsigned m = 0; m < SAFETY_MODE_COUNT; m++) {
        printf("MODE_%s = %u\n", safety_mode_name((safety_mode_t)m), m);
    }
    printf("\n# Causes (SAFETY_CAUSE_LIST): index = safety_cause_t = hrc.lcmt_fw_telemetry cause\n");
    printf("CAUSES = (");
    for (unsigned c = 0; c < SAFETY_CAUSE_COUNT; c++) {
        printf("%s\"%s\"", sep(c, 6u), safety_cause_name((safety_cause_t)c));
    }
    printf(")\n# the fault conditions\nFAULT_CAUSES = frozenset((");
    for (unsigned c = 0, n = 0; c < SAFETY_CAUSE_COUNT; c++) {
        if (safety_cause_is_fault((safety_cause_t)c)) {
            printf("%s%u", sep(n++, 16u), c);
        }
    }
    printf("))\n");
    for (unsigned c = 0; c < SAFETY_CAUSE_COUNT; c++) {
        print_upper("CAUSE_", safety_cause_name((safety_cause_t)c));
        printf(" = %u\n", c);
    }
    printf("\n# Runtime monitors (FW_CTRL_MON_LIST): bits of the firmware's telemetry monitors (fwsim's\n"
           "# CSV column 'monitors'). The wire's monitor_flags has its own values: hrc.lcmt_fw_telemetry\n"
           "# MON_<name>, the same names.\nMONITOR_BITS = {\n    ");
    for (unsigned b = 0, n = 0; b < 32u; b++) {
        if ((FW_CTRL_MON_ALL & (1u << b)) != 0u) {
            printf("%s\"%s\": %u", sep(n++, 4u), fw_ctrl_monitor_name(1u << b), 1u << b);
        }
    }
    printf(",\n}\n");
}

/* The firmware's defaults (fw_ctrl_cfg_default at 1 ms) of the scenario keys the tools fall back
 * on when a scenario file leaves them out, by scenario id; names and units as in the file. */
static void print_defaults(void)
{
    printf("\n# Firmware defaults per scenario id (fw_ctrl_cfg_default, 1 ms) of scenario-file keys\n"
           "SCENARIO_DEFAULTS = {\n");
    for (uint32_t id = 1u; id <= 5u; id++) {
        fw_ctrl_cfg_t c;
        if (fw_ctrl_cfg_default(&c, id, FW_R(0.001)) != FW_OK) {
            continue;
        }
        printf("    %u: {\"r_stop_m\": %s, \"r_release_m\": %s, \"accept_radius_m\": %s, \"vf_r_accept_m\": %s,\n"
               "        \"lspb_v_max_mps\": %s, \"vf_v_max_mps\": %s, \"joint_cap_radps\": %s, \"step_cap_deg\": %s,\n",
               id, pynum((double)c.safety.sup.r_stop), pynum((double)c.safety.sup.r_release),
               pynum((double)c.accept_radius), pynum((double)c.vfield.r_accept), pynum((double)c.lspb.v_max),
               pynum((double)c.vfield.v_max), pynum((double)c.ik.dq_cap[0]),
               pynum((double)c.ik.step_max * 180.0 / PI));
        printf("        \"r_caution_m\": %s, \"h_caution_m\": %s},\n", pynum((double)c.safety.sup.r_caution),
               pynum((double)c.safety.sup.h_caution));
    }
    printf("}\n");
}

void print_python_facts(void)
{
    printf("\"\"\"The robot's and the firmware's facts for the Python tools.\n\n"
           "GENERATED by tools/urdfgen --python from firmware/kin/panda_model.c, firmware/safety/safety.h\n"
           "(SAFETY_MODE_LIST, SAFETY_CAUSE_LIST), firmware/ctrl/ctrl.h (FW_CTRL_MON_LIST) and\n"
           "fw_ctrl_cfg_default. Do not edit: run `make urdf` (make test fails when this file is stale).\n"
           "\"\"\"\n\n");
    print_robot();
    print_lists();
    print_defaults();
}

#define CHANNEL_ROW_(macro, type) {#macro, macro, type},
void print_python_channels(void)
{
    static const struct {
        const char *macro, *name, *type;
    } rows[] = {HRC_CHANNEL_LIST(CHANNEL_ROW_)};
    const size_t prefix = strlen("HRC_CHANNEL_");
    printf("\"\"\"LCM channel names of the cell and their message types.\n\n"
           "GENERATED by tools/urdfgen --channels from lcmtypes/hrc_channels.h (the one place they are\n"
           "written; C and C++ use its macros). Do not edit: run `make urdf` (make test fails when this\n"
           "file is stale).\n\"\"\"\n\n");
    for (size_t i = 0; i < sizeof rows / sizeof rows[0]; i++) {
        printf("%s = \"%s\"\n", rows[i].macro + prefix, rows[i].name);
    }
    printf("\n# channel -> \"package.type\" of its messages\nTYPES = {\n");
    for (size_t i = 0; i < sizeof rows / sizeof rows[0]; i++) {
        printf("    %s: \"%s\",\n", rows[i].macro + prefix, rows[i].type);
    }
    printf("}\n");
}
#undef CHANNEL_ROW_

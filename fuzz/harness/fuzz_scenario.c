/*
 * fuzz_scenario.c - the scenario file reader (firmware/port/host/cfg_ini.c, scenario.c) on
 * arbitrary bytes.
 *
 * Invariants: the reader never crashes (sanitizers); a refused file gets a non-empty error that
 * names the file; an accepted one is a configuration the controller accepts (fw_ctrl_init),
 * with q0 inside the joint limits, a finite positive duration and period, and NUL-terminated
 * strings; and a file with a NUL byte in it is refused by fw_scenario_load (the reader must not
 * silently ignore the rest of the file).
 */
#define _GNU_SOURCE
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

#include "ctrl.h"
#include "fuzz_check.h"
#include "panda_model.h"
#include "scenario.h"

static void check_accepted(const fw_scenario_t *s)
{
    static fw_ctrl_t ctrl; /* large: not on the stack */
    const char *why = NULL;
    FUZZ_REQUIRE(fw_ctrl_init(&ctrl, &s->ctrl, &why) == FW_OK, "accepted scenario refused by fw_ctrl_init: %s",
                 why ? why : "?");
    FUZZ_REQUIRE(panda_check_joint_limits(s->q0, FW_R(0.0)) == FW_OK, "accepted q0 outside the joint limits");
    FUZZ_REQUIRE(isfinite((double)s->duration_s) && s->duration_s > 0, "duration %g", (double)s->duration_s);
    FUZZ_REQUIRE(isfinite((double)s->ctrl.dt) && s->ctrl.dt > 0, "period %g", (double)s->ctrl.dt);
    FUZZ_REQUIRE(memchr(s->name, '\0', sizeof s->name) != NULL, "name not terminated");
    FUZZ_REQUIRE(memchr(s->trace, '\0', sizeof s->trace) != NULL, "trace not terminated");
    FUZZ_REQUIRE(s->human >= SCENARIO_HUMAN_NONE && s->human <= SCENARIO_HUMAN_SYNTHETIC, "human %d", (int)s->human);
}

/* The file path of the reader, on an in-memory file: bytes with a NUL must be refused. */
static void check_load_refuses_nul(const uint8_t *data, size_t size)
{
    const int fd = memfd_create("fuzz_scenario", 0);
    if (fd < 0) {
        return;
    }
    if (write(fd, data, size) == (ssize_t)size) {
        char path[64];
        snprintf(path, sizeof path, "/proc/self/fd/%d", fd);
        static fw_scenario_t s;
        char err[CFG_ERR_LEN] = "";
        FUZZ_REQUIRE(fw_scenario_load(path, FW_R(0.0), &s, err) != 0, "a file with a NUL byte was accepted");
        FUZZ_REQUIRE(err[0] != '\0', "refused without a reason");
    }
    close(fd);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > 65536u) {
        return 0;
    }
    if (memchr(data, '\0', size) != NULL) {
        check_load_refuses_nul(data, size);
        return 0;
    }
    char *text = malloc(size + 1u);
    memcpy(text, data, size);
    text[size] = '\0';
    static fw_scenario_t s;
    char err[CFG_ERR_LEN];
    memset(err, 'x', sizeof err);
    /* the first byte picks a period override (0: the file's) so that path is covered too */
    const fw_real override = (size > 0u && (data[0] & 1u)) ? FW_R(0.005) : FW_R(0.0);
    const int rc = fw_scenario_parse("fuzz.ini", text, override, &s, err);
    if (rc == 0) {
        check_accepted(&s);
    } else {
        FUZZ_REQUIRE(rc == -1, "return code %d", rc);
        FUZZ_REQUIRE(memchr(err, '\0', sizeof err) != NULL, "error not terminated");
        FUZZ_REQUIRE(strncmp(err, "fuzz.ini", 8) == 0, "error does not name the file: %.80s", err);
    }
    free(text);
    return 0;
}

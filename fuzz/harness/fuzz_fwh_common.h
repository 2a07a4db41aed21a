/*
 * fuzz_fwh_common.h - what the fw_host handler harnesses share: a port (fwh_t) initialised once
 * from a built-in S4 scenario with authentication on and a fixed test key, copied fresh for
 * every input, and the checks after every handled message.
 */
#ifndef FUZZ_FWH_COMMON_H
#define FUZZ_FWH_COMMON_H

#include <math.h>
#include <string.h>

#include "fuzz_check.h"
#include "fuzz_hal.h"
#include "fwh_core.h"

/* The test key: 0x00 0x01 ... 0x1f. Never a cell's key. */
static void fuzz_test_key(uint8_t key[HRC_AUTH_KEY_SIZE])
{
    for (unsigned i = 0; i < HRC_AUTH_KEY_SIZE; i++) {
        key[i] = (uint8_t)i;
    }
}

static const char FUZZ_FWH_SCENARIO[] = "[scenario]\nid = 4\nduration_s = 12\n"
                                        "[timing]\nperiod_s = 0.001\n"
                                        "[primary_task]\ntype = lspb\ngoal_W_m = 0.468, -0.360, 1.300\n"
                                        "[solver]\ntask = translation\n"
                                        "[safety]\nr_stop_m = 0.25\nr_release_m = 0.28\n"
                                        "[human]\nsource = none\n";

/* The template port, made once; each input starts from a copy. */
static fwh_t *fuzz_fwh_template(void)
{
    static fwh_t tmpl;
    static int ready = 0;
    if (!ready) {
        static fw_scenario_t sc;
        char err[CFG_ERR_LEN];
        FUZZ_REQUIRE(fw_scenario_parse("fuzz-s4", FUZZ_FWH_SCENARIO, FW_R(0.0), &sc, err) == 0, "%s", err);
        fwh_cfg_t cfg;
        fwh_cfg_default(&cfg);
        cfg.auth = true;
        fuzz_test_key(cfg.key);
        const char *why = NULL;
        fuzz_hal_set(0u, 1000u);
        FUZZ_REQUIRE(fwh_init(&tmpl, &sc, &cfg, &why) == 0, "fwh_init: %s", why ? why : "?");
        ready = 1;
    }
    return &tmpl;
}

/* After an accepted status: one tick ran; its command and telemetry are encoded and finite. */
static void fuzz_check_tick_out(const fwh_out_t *o)
{
    FUZZ_REQUIRE(o->command_len > 0 && o->command_len <= (int)FWH_MAX_MSG, "command_len %d", o->command_len);
    FUZZ_REQUIRE(o->telemetry_len > 0 && o->telemetry_len <= (int)FWH_MAX_MSG, "telemetry_len %d", o->telemetry_len);
    for (unsigned i = 0; i < FW_CTRL_NJ; i++) {
        FUZZ_REQUIRE(isfinite((double)o->out.q_cmd[i]) && isfinite((double)o->out.dq_cmd[i]),
                     "joint %u: command not finite", i);
    }
}

/* The verdict bookkeeping: the reason is a known one, the verdict names the input kind, and
 * the port's counters of that kind went up by exactly one. */
static void fuzz_check_verdict(const fwh_t *h, fwh_input_t kind, fwh_reason_t r, uint32_t total_before)
{
    FUZZ_REQUIRE((unsigned)r < FWH_REASON_COUNT, "reason %d", (int)r);
    FUZZ_REQUIRE(h->verdict.kind == kind && h->verdict.reason == r, "verdict %d/%d", (int)h->verdict.kind,
                 (int)h->verdict.reason);
    const uint32_t total = fwh_count(h, kind, FWH_REASON_ACCEPTED) + fwh_rejected(h, kind);
    FUZZ_REQUIRE(total == total_before + 1u, "counters: %u after %u", total, total_before);
}

static uint32_t fuzz_total(const fwh_t *h, fwh_input_t kind)
{
    return fwh_count(h, kind, FWH_REASON_ACCEPTED) + fwh_rejected(h, kind);
}

#endif

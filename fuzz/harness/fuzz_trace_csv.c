/*
 * fuzz_trace_csv.c - the human trace CSV reader (firmware/port/host/trace_csv.c) on arbitrary
 * bytes, and every accepted frame through trace_to_skeleton (what hostsim and fwsim send).
 *
 * Invariants: no crash; refused -> -1 with an error naming the file; accepted -> at least one
 * frame, t finite and strictly increasing, a valid frame has every coordinate finite, and the
 * skeleton stamps (t_us) never decrease (t does not overflow them), with the joint mask set for the finite
 * joints.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_check.h"
#include "trace_csv.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > 262144u || memchr(data, '\0', size) != NULL) {
        return 0; /* trace_load refuses a NUL byte before parsing */
    }
    char *text = malloc(size + 1u);
    memcpy(text, data, size);
    text[size] = '\0';
    trace_t tr;
    char err[256];
    const int rc = trace_parse("fuzz.csv", text, &tr, err, sizeof err);
    if (rc != 0) {
        FUZZ_REQUIRE(rc == -1, "rc %d", rc);
        FUZZ_REQUIRE(strncmp(err, "fuzz.csv", 8) == 0, "error does not name the file: %.80s", err);
        FUZZ_REQUIRE(tr.n == 0 && tr.frames == NULL, "refused trace keeps frames");
    } else {
        FUZZ_REQUIRE(tr.n >= 1u && tr.frames != NULL, "accepted without frames");
        int64_t prev_us = 0;
        for (size_t k = 0; k < tr.n; k++) {
            const trace_frame_t *f = &tr.frames[k];
            FUZZ_REQUIRE(isfinite(f->t), "frame %zu: t not finite", k);
            FUZZ_REQUIRE(k == 0 || f->t > tr.frames[k - 1].t, "frame %zu: t does not increase", k);
            safety_skeleton_t sk;
            trace_to_skeleton(&tr, k, 0.0, &sk);
            FUZZ_REQUIRE(sk.seq == (uint32_t)(k + 1u), "frame %zu: seq %u", k, (unsigned)sk.seq);
            FUZZ_REQUIRE(k == 0 || sk.t_us >= prev_us, "frame %zu: stamp %lld us after %lld us (t = %g after %g)", k,
                         (long long)sk.t_us, (long long)prev_us, f->t, tr.frames[k - 1].t);
            prev_us = sk.t_us;
            for (unsigned j = 0; j < SAFETY_NUM_SKEL_JOINTS; j++) {
                const bool fin = isfinite(f->p_W[j][0]) && isfinite(f->p_W[j][1]) && isfinite(f->p_W[j][2]);
                FUZZ_REQUIRE(!f->valid || fin, "frame %zu valid with joint %u not finite", k, j);
                FUZZ_REQUIRE(((sk.joint_mask >> j) & 1u) == (fin ? 1u : 0u), "frame %zu joint %u mask", k, j);
                FUZZ_REQUIRE(fw_isfinite(sk.p_S[j].v[0]) && fw_isfinite(sk.p_S[j].v[1]) && fw_isfinite(sk.p_S[j].v[2]),
                             "frame %zu joint %u: skeleton position not finite", k, j);
            }
            FUZZ_REQUIRE(sk.valid == f->valid, "frame %zu valid flag", k);
        }
        trace_free(&tr);
    }
    free(text);
    return 0;
}

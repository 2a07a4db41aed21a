/*
 * fuzz_fwh_raw.c - fw_host's LCM handlers (firmware/port/host/fw_host/fwh_core.c: fwh_on_status,
 * fwh_on_skeleton, fwh_on_task) on raw bytes, as the LCM subscriptions hand them over.
 *
 * Input: records [kind][flags][len hi][len lo][len bytes]...; kind % 3 picks the handler
 * (status, skeleton, task). flags bit 0 stamps the CRC over the bytes and bit 1 signs them with
 * the test key (tag, then CRC), so arbitrary bytes get past checks 1-2 into the decoder.
 *
 * Invariants: no crash (sanitizers); every message gets one verdict of a known reason, counted
 * once; a protected message whose CRC or tag is wrong is never accepted; an accepted status
 * runs one tick with a finite command.
 */
#include <stdlib.h>

#include "fuzz_fwh_common.h"
#include "fw_fault.h"
#include "hrc_crc.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static fwh_t h;
    static fwh_out_t out;
    static uint8_t key[HRC_AUTH_KEY_SIZE];
    memcpy(&h, fuzz_fwh_template(), sizeof h);
    fw_fault_clear(); /* the fault log is global: each input starts with an empty one */
    fuzz_test_key(key);
    fuzz_hal_set(0u, 1000u);
    size_t p = 0;
    for (unsigned n = 0; n < 64u && p + 4u <= size; n++) {
        const uint8_t kind = data[p] % 3u;
        const uint8_t flags = data[p + 1];
        size_t len = ((size_t)data[p + 2] << 8) | data[p + 3];
        p += 4u;
        len = (len > size - p) ? size - p : len;
        uint8_t *msg = malloc(len > 0 ? len : 1u); /* exact size: ASan sees any read past the end */
        memcpy(msg, data + p, len);
        p += len;
        if (kind != 0u && (flags & 2u)) {
            (void)hrc_auth_sign(msg, len, key);
        } else if (kind != 0u && (flags & 1u)) {
            (void)hrc_crc_stamp(msg, len);
        }
        const bool crc_ok = hrc_crc_check(msg, len) == HRC_CRC_OK;
        const bool tag_ok = hrc_auth_check(msg, len, key) == HRC_AUTH_OK;
        fwh_reason_t r;
        if (kind == 0u) {
            const uint32_t before = fuzz_total(&h, FWH_INPUT_STATUS);
            r = fwh_on_status(&h, msg, len, &out);
            fuzz_check_verdict(&h, FWH_INPUT_STATUS, r, before);
            if (r == FWH_REASON_ACCEPTED) {
                fuzz_check_tick_out(&out);
            }
        } else {
            const fwh_input_t k = (kind == 1u) ? FWH_INPUT_SKELETON : FWH_INPUT_TASK;
            const uint32_t before = fuzz_total(&h, k);
            r = (kind == 1u) ? fwh_on_skeleton(&h, msg, len) : fwh_on_task(&h, msg, len);
            fuzz_check_verdict(&h, k, r, before);
            FUZZ_REQUIRE(r != FWH_REASON_ACCEPTED || (crc_ok && tag_ok), "accepted with crc %d tag %d", crc_ok, tag_ok);
            FUZZ_REQUIRE(crc_ok || r == FWH_REASON_CRC, "bad CRC judged %s", fwh_reason_name(r));
            FUZZ_REQUIRE(!crc_ok || tag_ok || r == FWH_REASON_AUTH, "bad tag judged %s", fwh_reason_name(r));
        }
        free(msg);
    }
    return 0;
}

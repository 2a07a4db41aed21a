/*
 * hrc_counts.h - check the array counts of the Drake wire types (drake.lcmt_panda_status,
 * drake.lcmt_panda_command) against the bytes before decoding them.
 *
 * lcm-gen's C decoders allocate every variable-length array from its count field before they
 * know the bytes hold it: a count of -1 or 2^31 - 1 asks malloc for an absurd size, and a
 * failed decode after an allocation does not free it (found by fuzz/harness/fuzz_fwh_raw.c and
 * fuzz_replay_log.c). These functions read the counts (big-endian int32 after the 8-byte
 * fingerprint and the int64 utime) and say whether every array they announce, and the fixed
 * fields after them, fit in `len` bytes; only then is the message decoded (so a decode can then
 * only fail at the fingerprint, before any allocation).
 */
#ifndef HRC_COUNTS_H
#define HRC_COUNTS_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* 1: num_joints >= 0 and its 8 arrays of doubles and the fields after them fit; 0 otherwise. */
int hrc_counts_fit_panda_status(const uint8_t *buf, size_t len);
/* 1: the three counts (position, velocity, torque) are >= 0 and their arrays and the field
 * after them fit; 0 otherwise. */
int hrc_counts_fit_panda_command(const uint8_t *buf, size_t len);

#ifdef __cplusplus
}
#endif

#endif /* HRC_COUNTS_H */

/*
 * hrc_auth.h - authentication of the protected safety inputs (hrc.lcmt_human_skeleton,
 * hrc.lcmt_task_command): HMAC-SHA256 (RFC 2104 / FIPS 198-1, libsodium's
 * crypto_auth_hmacsha256) with the cell's 32-byte key.
 *
 * Wire layout of a protected message: [8-byte fingerprint][fields...][auth_tag 32][crc32 4].
 * The tag covers bytes [0, len - 36): the fingerprint and every field before it, so seq,
 * source_id and cell_id are authenticated with the payload. The CRC (hrc_crc.h) then covers
 * everything before it, the tag included.
 *
 *   sender:   n = encode(...); hrc_auth_sign(buf, n, key);   (tag, then CRC)
 *   receiver: hrc_crc_check first (the channel's faults), then hrc_auth_check (constant time).
 *
 * A CRC catches a corrupted frame; only the tag stops a frame someone computed the CRC for.
 */
#ifndef HRC_AUTH_H
#define HRC_AUTH_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define HRC_AUTH_KEY_SIZE 32u  /* [bytes] */
#define HRC_AUTH_TAG_SIZE 32u  /* [bytes] */
/* smallest protected message: fingerprint + tag + crc32 [bytes] */
#define HRC_AUTH_MIN_MESSAGE (8u + HRC_AUTH_TAG_SIZE + 4u)

typedef enum {
    HRC_AUTH_OK = 0,        /* the tag is the HMAC of the bytes under the key */
    HRC_AUTH_BAD_TAG = 1,   /* forged, unsigned, or signed with another key */
    HRC_AUTH_TOO_SHORT = 2, /* shorter than HRC_AUTH_MIN_MESSAGE, or a NULL pointer */
    HRC_AUTH_NO_LIBRARY = 3 /* libsodium failed to initialise */
} hrc_auth_result_t;

/* Write the tag into bytes [len - 36, len - 4) and then stamp the CRC. */
hrc_auth_result_t hrc_auth_sign(uint8_t *buf, size_t len, const uint8_t key[HRC_AUTH_KEY_SIZE]);
/* Check the tag in constant time (the CRC is checked separately, before). */
hrc_auth_result_t hrc_auth_check(const uint8_t *buf, size_t len, const uint8_t key[HRC_AUTH_KEY_SIZE]);

/* Read a key file: 64 hexadecimal digits (optionally followed by a newline). The file must be
 * a regular file readable by its owner only (no group or other permission bits): a key others
 * can read authenticates nothing. 0, or -1 with why filled. */
int hrc_auth_load_key(const char *path, uint8_t key[HRC_AUTH_KEY_SIZE], char *why, size_t why_len);

#ifdef __cplusplus
}
#endif

#endif /* HRC_AUTH_H */

/* sha256.h - SHA-256 (FIPS 180-4) for run hashes and manifests (host side): a thin wrapper of
 * libsodium's crypto_hash_sha256 (the library the port already uses for the inputs' HMAC). */
#ifndef SHA256_H
#define SHA256_H

#include <stddef.h>

#include <sodium/crypto_hash_sha256.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    crypto_hash_sha256_state st; /* libsodium's streaming state (caller-owned, no heap) */
} sha256_t;

void sha256_init(sha256_t *s);
void sha256_update(sha256_t *s, const void *data, size_t len);
/* Finish and write the 64 lowercase hex digits and a NUL to hex[65]. */
void sha256_hex(sha256_t *s, char hex[65]);

#ifdef __cplusplus
}
#endif

#endif

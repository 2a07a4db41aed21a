/* sha256.c - SHA-256 through libsodium (see sha256.h). libsodium's SHA-256 needs no
 * sodium_init(): that sets up the random generator and CPU dispatch, which it does not use. */
#include "sha256.h"

#include <sodium/utils.h>

void sha256_init(sha256_t *s) { (void)crypto_hash_sha256_init(&s->st); }

void sha256_update(sha256_t *s, const void *data, size_t len)
{
    (void)crypto_hash_sha256_update(&s->st, (const unsigned char *)data, (unsigned long long)len);
}

void sha256_hex(sha256_t *s, char hex[65])
{
    unsigned char digest[crypto_hash_sha256_BYTES];
    (void)crypto_hash_sha256_final(&s->st, digest);
    (void)sodium_bin2hex(hex, 65, digest, sizeof digest);
}

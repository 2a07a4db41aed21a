/* hrc_auth.c - HMAC-SHA256 tag of the protected LCM messages (see hrc_auth.h). */
#define _POSIX_C_SOURCE 200809L
#include "hrc_auth.h"

#include <errno.h>
#include <fcntl.h>
#include <sodium.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "hrc_crc.h"

#if crypto_auth_hmacsha256_BYTES != HRC_AUTH_TAG_SIZE || crypto_auth_hmacsha256_KEYBYTES != HRC_AUTH_KEY_SIZE
#error "libsodium's HMAC-SHA256 sizes differ from the wire's"
#endif

static int ready(void)
{
    return sodium_init() >= 0; /* 0 first time, 1 already initialised, -1 failure */
}

hrc_auth_result_t hrc_auth_sign(uint8_t *buf, size_t len, const uint8_t key[HRC_AUTH_KEY_SIZE])
{
    if (buf == NULL || key == NULL || len < HRC_AUTH_MIN_MESSAGE) {
        return HRC_AUTH_TOO_SHORT;
    }
    if (!ready()) {
        return HRC_AUTH_NO_LIBRARY;
    }
    const size_t covered = len - HRC_AUTH_TAG_SIZE - HRC_CRC_FIELD_SIZE;
    crypto_auth_hmacsha256(buf + covered, buf, (unsigned long long)covered, key);
    return (hrc_crc_stamp(buf, len) == HRC_CRC_OK) ? HRC_AUTH_OK : HRC_AUTH_TOO_SHORT;
}

hrc_auth_result_t hrc_auth_check(const uint8_t *buf, size_t len, const uint8_t key[HRC_AUTH_KEY_SIZE])
{
    if (buf == NULL || key == NULL || len < HRC_AUTH_MIN_MESSAGE) {
        return HRC_AUTH_TOO_SHORT;
    }
    if (!ready()) {
        return HRC_AUTH_NO_LIBRARY;
    }
    const size_t covered = len - HRC_AUTH_TAG_SIZE - HRC_CRC_FIELD_SIZE;
    /* constant time in the tag's value (libsodium compares with crypto_verify_32) */
    return (crypto_auth_hmacsha256_verify(buf + covered, buf, (unsigned long long)covered, key) == 0) ? HRC_AUTH_OK
                                                                                                       : HRC_AUTH_BAD_TAG;
}

static int hex_digit(int c)
{
    if (c >= '0' && c <= '9') {
        return c - '0';
    }
    if (c >= 'a' && c <= 'f') {
        return c - 'a' + 10;
    }
    if (c >= 'A' && c <= 'F') {
        return c - 'A' + 10;
    }
    return -1;
}

int hrc_auth_load_key(const char *path, uint8_t key[HRC_AUTH_KEY_SIZE], char *why, size_t why_len)
{
    const int fd = open(path, O_RDONLY | O_NOFOLLOW);
    if (fd < 0) {
        snprintf(why, why_len, "%s: cannot open the key file (%s)", path, strerror(errno));
        return -1;
    }
    struct stat st;
    char text[2 * HRC_AUTH_KEY_SIZE + 3];
    ssize_t n = -1;
    int rc = -1;
    if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        snprintf(why, why_len, "%s: not a regular file", path);
    } else if ((st.st_mode & (S_IRWXG | S_IRWXO)) != 0) {
        snprintf(why, why_len, "%s: the key file is readable by others (mode %03o): chmod 600 it", path,
                 (unsigned)(st.st_mode & 0777));
    } else if ((n = read(fd, text, sizeof text)) < (ssize_t)(2 * HRC_AUTH_KEY_SIZE) ||
               (n > (ssize_t)(2 * HRC_AUTH_KEY_SIZE) && !(n == (ssize_t)(2 * HRC_AUTH_KEY_SIZE + 1) &&
                                                          text[2 * HRC_AUTH_KEY_SIZE] == '\n'))) {
        snprintf(why, why_len, "%s: a key file holds 64 hexadecimal digits (and a newline), nothing else", path);
    } else {
        rc = 0;
        for (size_t i = 0; i < HRC_AUTH_KEY_SIZE && rc == 0; i++) {
            const int hi = hex_digit((unsigned char)text[2 * i]), lo = hex_digit((unsigned char)text[2 * i + 1]);
            if (hi < 0 || lo < 0) {
                snprintf(why, why_len, "%s: not a hexadecimal digit at position %zu", path, 2 * i + (hi < 0 ? 0u : 1u));
                rc = -1;
            } else {
                key[i] = (uint8_t)((hi << 4) | lo);
            }
        }
    }
    sodium_memzero(text, sizeof text);
    close(fd);
    return rc;
}

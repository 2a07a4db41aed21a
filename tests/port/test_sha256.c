/* tests/port/test_sha256.c - the SHA-256 wrapper (firmware/port/host/sha256.c on libsodium)
 * against the FIPS 180-4 / NIST example digests, fed whole, in pieces and byte by byte. */
#include <string.h>

#include "sha256.h"
#include "test_support.h"

static void digest(const char *msg, size_t repeat, char hex[65])
{
    sha256_t s;
    sha256_init(&s);
    for (size_t i = 0; i < repeat; i++) {
        sha256_update(&s, msg, strlen(msg));
    }
    sha256_hex(&s, hex);
}

static void test_known_digests(void **state)
{
    (void)state;
    char hex[65];
    digest("abc", 1, hex);
    assert_string_equal(hex, "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    digest("", 1, hex);
    assert_string_equal(hex, "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    digest("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq", 1, hex);
    assert_string_equal(hex, "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
    digest("a", 1000000, hex); /* one million 'a', fed one byte at a time */
    assert_string_equal(hex, "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

/* The two-block NIST message in pieces across the 64-byte block boundary, with empty updates. */
static void test_pieces_give_the_digest_of_the_whole(void **state)
{
    (void)state;
    const char *msg = "abcdefghbcdefghicdefghijdefghijkefghijklfghijklmghijklmnhijklmnoijklmnopjklmnopqklmnopqrlmnopqrsmnopqrstnopqrstu";
    const size_t n = strlen(msg), cuts[] = {0, 1, 63, 64, 65, 100, n};
    char hex[65];
    for (size_t c = 0; c < sizeof cuts / sizeof cuts[0]; c++) {
        sha256_t s;
        sha256_init(&s);
        sha256_update(&s, msg, cuts[c]);
        sha256_update(&s, NULL, 0);
        sha256_update(&s, msg + cuts[c], n - cuts[c]);
        sha256_hex(&s, hex);
        assert_string_equal(hex, "cf5b16a778af8380036ce59e7b0492370b249b11e8f07a51afac45037afee9d1");
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_known_digests),
                                       cmocka_unit_test(test_pieces_give_the_digest_of_the_whole)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}

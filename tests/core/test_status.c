/* tests/core/test_status.c - the status codes' names are the stable strings logs, fwcli and
 * fw_host print (fw_status.h): each code has its own, and a value outside the enum is
 * "unknown", never a crash or another code's name. */
#include "test_support.h"

#include <string.h>

#include "fw_status.h"

static void test_every_status_has_its_own_stable_name(void **state)
{
    (void)state;
    static const char *const WANT[] = {"ok", "bad_argument", "bad_size", "nan_inf", "singular",
                                       "no_convergence", "out_of_range", "bad_state"};
    for (int i = 0; i < (int)(sizeof WANT / sizeof WANT[0]); i++) {
        assert_string_equal(fw_status_name((fw_status_t)i), WANT[i]);
    }
    assert_string_equal(fw_status_name((fw_status_t)8), "unknown");
    assert_string_equal(fw_status_name((fw_status_t)-1), "unknown");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_status_has_its_own_stable_name),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

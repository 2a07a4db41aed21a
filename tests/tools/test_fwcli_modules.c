/* tests/tools/test_fwcli_modules.c - fwcli svd, dls, lspb, distance and supervisor end to end
 * (docs/DESIGN.md §11): answers checked against independent arithmetic done here, and bad lines
 * answered with {"error": ...} while the session goes on. */
#include "fwcli_run.h"

static double num(const cJSON *o, const char *key, int i)
{
    const cJSON *x = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(o, key), i);
    return cJSON_IsNumber(x) ? x->valuedouble : NAN;
}

static void test_svd_reconstructs_the_matrix_with_orthonormal_factors(void **state)
{
    (void)state;
    fwcli_result_t r = fwcli_run("svd", "{\"A\":[[1,2,0.5],[3,4,-1]]}\n{\"A\":[[1,2],[3]]}\n{\"A\":[]}\n");
    assert_int_equal(r.n, 3);
    const double A[2][3] = {{1, 2, 0.5}, {3, 4, -1}};
    for (int i = 0; i < 2; i++) {
        for (int j = 0; j < 3; j++) {
            double x = 0.0; /* sum_k U[i][k] s[k] V[j][k] */
            for (int k = 0; k < 2; k++) {
                x += fwcli_mat(&r, 0, "U", i, k) * num(r.json[0], "s", k) * fwcli_mat(&r, 0, "V", j, k);
            }
            assert_close(x, A[i][j], 1e-12);
        }
    }
    for (int a = 0; a < 3; a++) {
        for (int b = 0; b < 3; b++) {
            double vtv = 0.0;
            for (int k = 0; k < 3; k++) {
                vtv += fwcli_mat(&r, 0, "V", k, a) * fwcli_mat(&r, 0, "V", k, b);
            }
            assert_close(vtv, a == b ? 1.0 : 0.0, 1e-12);
        }
    }
    assert_true(num(r.json[0], "s", 0) >= num(r.json[0], "s", 1));
    assert_true(fwcli_is_error(&r, 1) && fwcli_is_error(&r, 2));
    fwcli_free(&r);
}

static void test_dls_matches_the_closed_form_and_n_is_the_null_space_projector(void **state)
{
    (void)state;
    fwcli_result_t r = fwcli_run("dls", "{\"J\":[[1,0,2],[0,1,1]],\"xdot\":[0.3,-0.2],\"lambda\":0.1}\n"
                                        "{\"J\":[[1,0]],\"xdot\":[1],\"lambda\":-1}\n");
    assert_int_equal(r.n, 2);
    /* closed form J^T (J J^T + l^2 I)^-1 xdot: J J^T = [[5,2],[2,2]] + 0.01 I */
    const double a = 5.01, b = 2.0, d = 2.01, det = a * d - b * b;
    const double y0 = (d * 0.3 - b * -0.2) / det, y1 = (-b * 0.3 + a * -0.2) / det;
    const double q[3] = {y0, y1, 2 * y0 + y1};
    for (int i = 0; i < 3; i++) {
        assert_close(num(r.json[0], "qdot", i), q[i], 1e-10);
    }
    /* null space of J is span (-2, -1, 1)/sqrt(6): N = n n^T */
    const double n[3] = {-2 / sqrt(6.0), -1 / sqrt(6.0), 1 / sqrt(6.0)};
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            assert_close(fwcli_mat(&r, 0, "N", i, j), n[i] * n[j], 1e-12);
        }
    }
    assert_true(fwcli_is_error(&r, 1)); /* negative lambda */
    fwcli_free(&r);
}

static void test_lspb_rises_monotonically_to_one_and_holds_through_a_pause(void **state)
{
    (void)state;
    fwcli_result_t r = fwcli_run("lspb", "{\"D\":0.2,\"theta\":0,\"v_max\":0.5,\"a_max\":2,\"w_max\":1,\"alpha_max\":1,"
                                         "\"j_max\":50,\"dt\":0.001,\"ticks\":2000}\n"
                                         "{\"D\":0.2,\"theta\":0,\"v_max\":0.5,\"a_max\":2,\"w_max\":1,\"alpha_max\":1,"
                                         "\"j_max\":50,\"dt\":0.001,\"ticks\":2000,\"pause\":[[200,700]]}\n"
                                         "{\"D\":0.2,\"theta\":0,\"v_max\":0,\"a_max\":2,\"w_max\":1,\"alpha_max\":1,"
                                         "\"j_max\":50,\"dt\":0.001,\"ticks\":10}\n");
    assert_int_equal(r.n, 3);
    for (int line = 0; line < 2; line++) {
        double prev = 0.0;
        for (int k = 0; k < 2000; k++) {
            const double s = num(r.json[line], "s", k);
            assert_true(s >= prev && s <= 1.0);
            prev = s;
        }
        assert_close(prev, 1.0, 0.0);
    }
    /* paused: from some tick after 200 until 700 s is frozen exactly */
    assert_close(num(r.json[1], "s", 600), num(r.json[1], "s", 690), 0.0);
    assert_close(num(r.json[1], "sdot", 650), 0.0, 0.0);
    assert_true(fwcli_is_error(&r, 2)); /* v_max = 0 */
    fwcli_free(&r);
}

static void test_distance_gives_signed_surface_distances_and_witnesses(void **state)
{
    (void)state;
    fwcli_result_t r = fwcli_run("distance", "{\"p\":[0.5,0,1],\"a\":[0,0,0],\"b\":[1,0,0],\"r\":0.1}\n"
                                             "{\"a1\":[0,0,0],\"b1\":[1,0,0],\"r1\":0.2,\"a2\":[0.5,-1,0.1],\"b2\":[0.5,1,0.1],\"r2\":0.2}\n"
                                             "{\"p\":[0,0,0],\"a\":[0,0,0],\"b\":[1,0,0],\"r\":null}\n");
    assert_int_equal(r.n, 3);
    assert_close(cJSON_GetObjectItemCaseSensitive(r.json[0], "d")->valuedouble, 0.9, 1e-15);
    assert_close(num(r.json[0], "w2", 2), 0.1, 1e-15);
    /* crossing capsules 0.1 apart on their axes with radii 0.2 + 0.2: penetration 0.3 */
    assert_close(cJSON_GetObjectItemCaseSensitive(r.json[1], "d")->valuedouble, -0.3, 1e-12);
    assert_true(fwcli_is_error(&r, 2));
    fwcli_free(&r);
}

static void test_supervisor_stops_on_the_first_sample_at_the_stop_radius(void **state)
{
    (void)state;
    fwcli_result_t r = fwcli_run("supervisor",
                                 "{\"cfg\":{\"dt\":0.01,\"t_release\":0.03},\"d_min\":[1,1,1,1,1,1,1,0.25,1,1,1,1,1],"
                                 "\"valid\":[true,true,true,true,true,true,true,true,true,true,true,true,true]}\n"
                                 "{\"d_min\":[1,1],\"valid\":[true]}\n"
                                 "{\"cfg\":{\"r_stop\":0.5,\"r_release\":0.3},\"d_min\":[1],\"valid\":[true]}\n"
                                 "{\"cfg\":{\"typo\":1},\"d_min\":[1],\"valid\":[true]}\n");
    assert_int_equal(r.n, 4);
    const cJSON *mode = cJSON_GetObjectItemCaseSensitive(r.json[0], "mode");
    const cJSON *en = cJSON_GetObjectItemCaseSensitive(r.json[0], "task_enabled");
    assert_string_equal(cJSON_GetArrayItem(mode, 7)->valuestring, "HOLD"); /* the very tick */
    assert_true(cJSON_IsFalse(cJSON_GetArrayItem(en, 7)));
    assert_true(cJSON_IsTrue(cJSON_GetArrayItem(en, 6)));
    /* release needs t_release = 3 ticks of clearance: ticks 8, 9, 10 -> RECOVERY at 10 */
    assert_string_equal(cJSON_GetArrayItem(mode, 9)->valuestring, "HOLD");
    assert_string_equal(cJSON_GetArrayItem(mode, 10)->valuestring, "RECOVERY");
    for (int i = 1; i < 4; i++) {
        assert_true(fwcli_is_error(&r, i));
    }
    fwcli_free(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_svd_reconstructs_the_matrix_with_orthonormal_factors),
        cmocka_unit_test(test_dls_matches_the_closed_form_and_n_is_the_null_space_projector),
        cmocka_unit_test(test_lspb_rises_monotonically_to_one_and_holds_through_a_pause),
        cmocka_unit_test(test_distance_gives_signed_surface_distances_and_witnesses),
        cmocka_unit_test(test_supervisor_stops_on_the_first_sample_at_the_stop_radius),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

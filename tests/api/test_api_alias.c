/* test_api_alias.c: eeh_case_get and eeh_case_get_number agree on an alias
 * (issue 20, item 19): vehicle.speed_kmh reads in km/h from both. Before
 * the fix eeh_case_get gave the target's text, "50" (m/s), where
 * eeh_case_get_number gave 180 (km/h). Reference: the alias's definition,
 * vehicle.speed = value / 3.6 (registry.c). */
#include <check.h>
#include <stdlib.h>

#include "eeh/api.h"
#include "testutil.h"

START_TEST(alias_text_is_its_number)
{
    eeh_case *c = NULL;
    eeh_error err = {0};
    ck_assert_msg(eeh_case_create(&c, NULL, &err) == EEH_OK, "%s", err.msg);
    double v = 0, ms = 0;
    char *text = NULL;
    ck_assert(eeh_case_get_number(c, "vehicle.speed_kmh", &v, &err) == EEH_OK);
    ck_assert(eeh_case_get_number(c, "vehicle.speed", &ms, &err) == EEH_OK);
    ck_assert_double_eq_tol(v, ms * 3.6, 1e-12 * v); /* the built-in study problem's speed in km/h */
    ck_assert(eeh_case_get(c, "vehicle.speed_kmh", &text, &err) == EEH_OK);
    ck_assert_double_eq_tol(strtod(text, NULL), v, 1e-9 * v);
    eeh_free(text);
    ck_assert(eeh_case_set(c, "vehicle.speed_kmh", "180", &err) == EEH_OK);
    ck_assert(eeh_case_get(c, "vehicle.speed", &text, &err) == EEH_OK);
    ck_assert_str_eq(text, "50");
    eeh_free(text);
    ck_assert(eeh_case_get(c, "vehicle.speed_kmh", &text, &err) == EEH_OK);
    ck_assert_str_eq(text, "180"); /* was "50" */
    eeh_free(text);
    ck_assert(eeh_case_set(c, "vehicle.speed_kmh", "252", &err) == EEH_OK);
    ck_assert(eeh_case_get(c, "vehicle.speed", &text, &err) == EEH_OK);
    ck_assert_str_eq(text, "70"); /* the key itself stays in m/s */
    eeh_free(text);
    ck_assert(eeh_case_get(c, "vehicle.speed_kmh", &text, &err) == EEH_OK);
    ck_assert_str_eq(text, "252");
    eeh_free(text);
    eeh_case_destroy(c);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("api_alias");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, alias_text_is_its_number);
    suite_add_tcase(s, tc);
    return eeht_run_suite(s);
}

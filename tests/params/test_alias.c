/* test_alias.c: vehicle.speed_kmh is an alias of vehicle.speed (one
 * parameter, two names and units), accepted wherever a key is: the
 * registry, problem files, the study's design variables.
 * Reference: 1 m/s = 3.6 km/h exactly; the stored value must be the same
 * double as value / 3.6 in m/s, so a problem given in km/h runs bit for bit
 * like the same problem given in m/s. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "eeh/params.h"
#include "eeh/problem.h"
#include "eeh/study.h"

START_TEST(alias_sets_the_parameter)
{
    eeh_params p;
    eeh_params_default(&p);
    eeh_error err = {0};
    ck_assert_msg(eeh_params_set(&p, "vehicle.speed_kmh", "250", &err) == EEH_OK, "%s", err.msg);
    ck_assert(p.speed == 250.0 / 3.6);
    double v;
    ck_assert_int_eq(eeh_params_get_number(&p, "vehicle.speed_kmh", &v, &err), EEH_OK);
    ck_assert_double_eq_tol(v, 250.0, 1e-12);
    ck_assert_int_eq(eeh_params_get_number(&p, "vehicle.speed", &v, &err), EEH_OK);
    ck_assert(v == 250.0 / 3.6);
    ck_assert_int_eq(eeh_params_set_number(&p, "vehicle.speed_kmh", 360.0, &err), EEH_OK);
    ck_assert(p.speed == 100.0);
    /* range: vehicle.speed's [0, 150] m/s is [0, 540] km/h, said in km/h */
    ck_assert_int_eq(eeh_params_set(&p, "vehicle.speed_kmh", "541", &err), EEH_E_INPUT);
    ck_assert_msg(strstr(err.msg, "vehicle.speed_kmh") && strstr(err.msg, "540] km/h"), "%s", err.msg);
    ck_assert(p.speed == 100.0); /* unchanged */
    ck_assert_int_eq(eeh_params_set(&p, "vehicle.speed_kmh", "fast", &err), EEH_E_INPUT);
    /* one concept, one place: the alias has no entry of its own in the
     * table (no second default, no second value in reports) */
    size_t n;
    const eeh_param_info *t = eeh_param_table(&n);
    for (size_t i = 0; i < n; i++) ck_assert_str_ne(t[i].key, "vehicle.speed_kmh");
    ck_assert_str_eq(eeh_param_find("vehicle.speed_kmh")->key, "vehicle.speed");
    ck_assert_str_eq(eeh_param_unit("vehicle.speed_kmh"), "km/h");
    ck_assert_str_eq(eeh_param_unit("vehicle.speed"), "m/s");
}
END_TEST

static const char *write_file(const char *name, const char *text)
{
    static char path[512];
    mkdir(EEH_TEST_TMP, 0777);
    snprintf(path, sizeof path, "%s/%s", EEH_TEST_TMP, name);
    FILE *f = fopen(path, "w");
    ck_assert_ptr_nonnull(f);
    fputs(text, f);
    fclose(f);
    return path;
}

START_TEST(alias_in_files_and_variables)
{
    eeh_problem pb;
    eeh_problem_create(&pb);
    eeh_error err = {0};
    ck_assert_msg(eeh_problem_read(&pb, write_file("kmh.ini", "[vehicle]\nspeed_kmh = 250 ; km/h\n"), &err) == EEH_OK,
                  "%s", err.msg);
    ck_assert(pb.params.speed == 250.0 / 3.6);
    eeh_problem_destroy(&pb);
    /* the same parameter twice, under both names: refused like any key given twice */
    eeh_problem_create(&pb);
    ck_assert_int_eq(eeh_problem_read(&pb, write_file("twice.ini", "[vehicle]\nspeed = 70\nspeed_kmh = 250\n"), &err),
                     EEH_E_INPUT);
    ck_assert_msg(strstr(err.msg, "twice.ini:3:") && strstr(err.msg, "twice"), "%s", err.msg);
    eeh_problem_destroy(&pb);
    /* a design variable in km/h */
    eeh_study st;
    ck_assert_msg(eeh_study_load(&st, write_file("var.ini", "[variable vehicle.speed_kmh]\nlower = 250\nupper = 350\n"
                                                            "[objective]\nmaximize = paf\n"),
                                 &err) == EEH_OK,
                  "%s", err.msg);
    ck_assert_int_eq((int)st.n_var, 1);
    ck_assert_double_eq(st.var[0].lower, 250.0);
    ck_assert_double_eq_tol(st.var[0].initial, 300.0, 1e-9); /* the default 300 km/h is inside */
    eeh_params p = st.base;
    ck_assert_int_eq(eeh_params_set_number(&p, st.var[0].key, 350.0, &err), EEH_OK);
    ck_assert(p.speed == 350.0 / 3.6);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("alias");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, alias_sets_the_parameter);
    tcase_add_test(tc, alias_in_files_and_variables);
    suite_add_tcase(s, tc);
    SRunner *sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    int failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed ? 1 : 0;
}

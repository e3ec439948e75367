/* test_overrides.c: `set = KEY=VALUE, ...` lists (src/study/core/overrides.c),
 * shared by [target] (calibration) and [scenario] (robust design). */
#include <check.h>
#include <math.h>
#include <string.h>

#include "study/core/overrides.h"
#include "testutil.h"

static eeh_problem_entry entry(const char *value)
{
    eeh_problem_entry en;
    memset(&en, 0, sizeof en);
    snprintf(en.section, sizeof en.section, "target t1");
    snprintf(en.key, sizeof en.key, "set");
    snprintf(en.value, sizeof en.value, "%s", value);
    en.line = 7;
    return en;
}

START_TEST(parse_and_apply)
{
    eeh_params base, p;
    eeh_params_default(&base);
    study_overrides ov;
    eeh_error err = {0};
    const char *text = " lever.EI = 1.29e4 ,lever.ratio=10, irregularity.kind=none ";
    eeh_problem_entry en = entry(text);
    ck_assert_msg(study_overrides_parse(&ov, "f.ini", &en, text, &base, &err) == EEH_OK, "%s", err.msg);
    ck_assert_uint_eq(ov.n, 3);
    ck_assert_str_eq(ov.key[0], "lever.EI");
    ck_assert_str_eq(ov.value[0], "1.29e4");
    ck_assert(study_overrides_has(&ov, "lever.ratio"));
    ck_assert(!study_overrides_has(&ov, "vehicle.speed"));
    p = base;
    ck_assert(study_overrides_apply(&ov, &p, &err) == EEH_OK);
    double v;
    ck_assert(eeh_params_get_number(&p, "lever.EI", &v, &err) == EEH_OK);
    ck_assert(v == 1.29e4); /* exact: the same decimal text as the registry parses */
    ck_assert(eeh_params_get_number(&p, "lever.ratio", &v, &err) == EEH_OK);
    ck_assert(v == 10.0);
    char buf[256];
    study_overrides_format(&ov, buf, sizeof buf);
    ck_assert_str_eq(buf, "lever.EI=1.29e4, lever.ratio=10, irregularity.kind=none");
    /* truncation never overruns */
    study_overrides_format(&ov, buf, 12);
    ck_assert_uint_eq(strlen(buf), 11);
}
END_TEST

/* A value may be a long file path: a scenario's `set =
 * irregularity.file=...` of a CSV in a deep clone (a 115-character path) was
 * refused "missing or too long value" when values held 95 characters. Here
 * a 200-character path, as much as a problem file's line (255 characters)
 * leaves beside the other assignment. */
START_TEST(long_path_value)
{
    eeh_params base;
    eeh_params_default(&base);
    char path[201], text[sizeof ((eeh_problem_entry *)0)->value];
    memset(path, 'd', sizeof path - 1);
    path[0] = '/';
    memcpy(path + sizeof path - 5, ".csv", 5);
    ck_assert_int_lt(snprintf(text, sizeof text, "irregularity.kind=csv, irregularity.file=%s", path), (int)sizeof text);
    study_overrides ov;
    eeh_error err = {0};
    eeh_problem_entry en = entry(text);
    ck_assert_msg(study_overrides_parse(&ov, "f.ini", &en, text, &base, &err) == EEH_OK, "%s", err.msg);
    ck_assert_uint_eq(ov.n, 2);
    ck_assert_str_eq(ov.value[1], path);
}
END_TEST

START_TEST(empty_list)
{
    eeh_params base;
    eeh_params_default(&base);
    study_overrides ov;
    eeh_error err = {0};
    ck_assert(study_overrides_parse(&ov, "f.ini", NULL, "  ", &base, &err) == EEH_OK);
    ck_assert_uint_eq(ov.n, 0);
    char buf[8] = "x";
    study_overrides_format(&ov, buf, sizeof buf);
    ck_assert_str_eq(buf, "");
}
END_TEST

/* Every bad list is refused with one line naming FILE:LINE, the section
 * and key of the entry, and what is wrong. */
static const struct { const char *text, *pattern; } bad_lists[] = {
    {"lever.EI", "is not KEY=VALUE"},
    {"lever.EI=1e4,", "empty assignment"},
    {",lever.EI=1e4", "empty assignment"},
    {"nosuch.key=1", "unknown key 'nosuch.key'"},
    {"lever.EI=1e4, lever.EI=2e4", "given twice"},
    {"lever.EI=", "missing or too long value"},
    {"=3", "bad key"},
    {"lever.EI=abc", "lever.EI"},
    {"lever.EI=-1", "lever.EI"},
    {"vehicle.speed=nan", "vehicle.speed"},
};

START_TEST(bad_list)
{
    eeh_params base;
    eeh_params_default(&base);
    study_overrides ov;
    eeh_error err = {0};
    eeh_problem_entry en = entry(bad_lists[_i].text);
    ck_assert_msg(study_overrides_parse(&ov, "f.ini", &en, bad_lists[_i].text, &base, &err) == EEH_E_INPUT,
                  "accepted '%s'", bad_lists[_i].text);
    ck_assert_msg(strncmp(err.msg, "f.ini:7: [target t1] set = '", 28) == 0, "%s", err.msg);
    ck_assert_msg(strstr(err.msg, bad_lists[_i].pattern) != NULL, "'%s': %s", bad_lists[_i].text, err.msg);
    ck_assert_msg(strchr(err.msg, '\n') == NULL, "not one line: %s", err.msg);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("overrides");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, parse_and_apply);
    tcase_add_test(tc, empty_list);
    tcase_add_test(tc, long_path_value);
    tcase_add_loop_test(tc, bad_list, 0, (int)(sizeof bad_lists / sizeof bad_lists[0]));
    suite_add_tcase(s, tc);
    return eeht_run_suite(s);
}

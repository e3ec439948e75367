/* test_parameter_set.c: `[problem] parameter_set = NAME` (src/params/sets.c,
 * src/io/problem.c): the named set's values replace the registry defaults,
 * the rest of the file overrides the set, the plain default is unchanged
 * without it, and misuse gets one line naming file:line.
 *
 * Reference: the set's own text (eeh_parameter_set_text) parsed on the
 * defaults; every registry key must then agree exactly (same parser, same
 * values), except the keys the file sets after it. */
#include <check.h>
#include <math.h>
#include <string.h>

#include "eeh/problem.h"
#include "testutil.h"

static eeh_status parse(eeh_problem *pb, const char *text, eeh_error *err)
{
    return eeh_problem_parse(pb, "t.ini", text, strlen(text), err);
}

START_TEST(paper_set_is_applied_then_overridden)
{
    size_t len = 0;
    const char *text = eeh_parameter_set_text("paper", &len);
    ck_assert_ptr_nonnull(text);
    eeh_problem ref, pb, plain;
    eeh_problem_create(&ref);
    eeh_problem_create(&pb);
    eeh_problem_create(&plain);
    eeh_error err = {0};
    ck_assert_msg(eeh_problem_parse(&ref, "(set)", text, len, &err) == EEH_OK, "%s", err.msg);
    ck_assert_int_eq((int)ref.n_extra, 0); /* model sections only */
    ck_assert_msg(parse(&pb, "[problem]\nparameter_set = paper\n[lever]\nratio = 3\n", &err) == EEH_OK, "%s", err.msg);
    size_t n;
    const eeh_param_info *t = eeh_param_table(&n);
    int differs_from_default = 0;
    for (size_t i = 0; i < n; i++) {
        if (t[i].type == EEH_PT_PATH || t[i].type == EEH_PT_LIST) continue;
        double a, b, d;
        eeh_params_get_number(&ref.params, t[i].key, &a, NULL);
        eeh_params_get_number(&pb.params, t[i].key, &b, NULL);
        eeh_params_get_number(&plain.params, t[i].key, &d, NULL);
        if (!strcmp(t[i].key, "lever.ratio")) {
            ck_assert(b == 3);
            continue;
        }
        ck_assert_msg(a == b, "%s: set %.17g, problem %.17g", t[i].key, a, b);
        differs_from_default |= a != d;
    }
    ck_assert(differs_from_default); /* the set is not the defaults */
    /* the defaults stay the plain default: lever.mass = 5 kg/m (registry) */
    double m;
    eeh_params_get_number(&plain.params, "lever.mass", &m, NULL);
    ck_assert(m == 5);
    eeh_problem_destroy(&ref);
    eeh_problem_destroy(&pb);
    eeh_problem_destroy(&plain);
}
END_TEST

static void fails(const char *text, const char *want1, const char *want2)
{
    eeh_problem pb;
    eeh_problem_create(&pb);
    eeh_error err = {0};
    ck_assert_int_eq(parse(&pb, text, &err), EEH_E_INPUT);
    ck_assert_msg(strstr(err.msg, want1) && strstr(err.msg, want2), "message: %s", err.msg);
    ck_assert_ptr_null(strchr(err.msg, '\n'));
    eeh_problem_destroy(&pb);
}

START_TEST(misuse_is_refused)
{
    fails("[lever]\nratio = 3\n[problem]\nparameter_set = paper\n", "t.ini:4: [problem] parameter_set = paper",
          "first entry");
    fails("[problem]\nparameter_set = papr\n", "t.ini:2: [problem] parameter_set = papr", "unknown set; allowed paper");
    fails("[problem]\nset = paper\n", "t.ini:2: [problem] set", "allowed parameter_set");
}
END_TEST

int main(void)
{
    Suite *s = suite_create("parameter_set");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, paper_set_is_applied_then_overridden);
    tcase_add_test(tc, misuse_is_refused);
    suite_add_tcase(s, tc);
    return eeht_run_suite(s);
}

/* test_resolution.c: a run whose step cannot resolve the model is refused,
 * and a run that loses wheel-rail contact says so (issue 7, item 9).
 *
 * Before: solver.dt = 0.01 s (the registry's maximum) ran 39 steps and
 * reported PAF 81 (converged: 278) and a max force of 224 kN (105 kN) as a
 * success; a 0.1 m / 0.1 m harmonic irregularity exited 0 with the wheels
 * in flight (force_max 0 in the window) and 206 W of "power".
 *
 * Criteria (eeh/sim.h, docs/model.md "Resolution"): at least
 * EEH_STEPS_PER_PERIOD = 12 steps per period of the wheelset on its contact
 * spring (201 Hz at the defaults: dt <= 4.144e-4 s), of the highest
 * excitation (support passing V / s, the irregularity's shortest
 * wavelength V / lambda) and of the lever's first mode unless the lever is
 * stiff (f1 >= 5 x the others). The thresholds come from the convergence
 * study in docs/model.md; here:
 * (a) every committed problem (every .ini in problems/, track runs) passes at every
 *     corner of its variables' box: the committed results are valid runs;
 * (b) the limits the messages state are the limits (just inside runs, just
 *     outside is refused), for each criterion;
 * (c) at the limit the default problem's PAF, power, max force and rail
 *     velocity rms are within 1 % of dt = 5e-5 s (reference: the fine run,
 *     self-convergence; measured -0.51 % PAF, the largest of the four);
 * (d) a run that loses contact is valid = 0 with a warning, and its
 *     summary.json says so. */
#include <dirent.h>
#include <jansson.h>

#include "cli/cli_testutil.h"
#include "eeh/evaluate.h"
#include "eeh/study.h"
#include "testutil.h"

static eeh_status plan(const eeh_params *p, eeh_run_plan *pl, eeh_error *err) { return eeh_run_plan_get(p, pl, err); }

/* (a) every committed problem, every corner of its variable box */
START_TEST(committed_problems_pass)
{
    DIR *d = opendir(EEH_SOURCE_DIR "/problems");
    ck_assert_ptr_nonnull(d);
    struct dirent *de;
    int n_checked = 0;
    while ((de = readdir(d))) {
        size_t len = strlen(de->d_name);
        if (len < 5 || strcmp(de->d_name + len - 4, ".ini")) continue;
        char path[1024];
        snprintf(path, sizeof path, "%s/problems/%s", EEH_SOURCE_DIR, de->d_name);
        eeh_problem pb;
        eeh_error err = {0};
        eeh_problem_create(&pb);
        ck_assert_msg(eeh_problem_read(&pb, path, &err) == EEH_OK, "%s: %s", de->d_name, err.msg);
        eeh_study st;
        memset(&st, 0, sizeof st);
        st.base = pb.params; /* a problem without [variable]: its base only */
        if (eeh_study_from_problem(&st, &pb, &err) != EEH_OK) st.n_var = 0;
        st.base = pb.params;
        eeh_problem_destroy(&pb);
        if (st.base.run_kind != EEH_RUN_TRACK) continue;
        for (unsigned c = 0; c < (1u << st.n_var); c++) {
            eeh_params p = st.base;
            for (size_t i = 0; i < st.n_var; i++) {
                double v = (c >> i) & 1 ? st.var[i].upper : st.var[i].lower;
                ck_assert(eeh_params_set_number(&p, st.var[i].key, v, &err) == EEH_OK);
            }
            eeh_run_plan pl;
            ck_assert_msg(plan(&p, &pl, &err) == EEH_OK, "%s, corner %u: %s", de->d_name, c, err.msg);
            n_checked++;
        }
    }
    closedir(d);
    printf("%d problem corners pass the resolution criteria\n", n_checked);
    ck_assert_int_ge(n_checked, 20);
}
END_TEST

/* the stated dt limit of p: refused just above, accepted just below */
static double limit_is_exact(eeh_params *p, const char *needle)
{
    eeh_run_plan pl;
    eeh_error err = {0};
    ck_assert_int_eq(eeh_params_set_number(p, "solver.dt", 1e-2, &err), EEH_OK);
    ck_assert_int_eq(plan(p, &pl, &err), EEH_E_INPUT);
    printf("%s\n", err.msg);
    ck_assert_msg(strstr(err.msg, "key 'solver.dt' = 0.01 s"), "%s", err.msg);
    ck_assert_msg(strstr(err.msg, needle), "'%s' lacks '%s'", err.msg, needle);
    const char *al = strstr(err.msg, "allowed <= ");
    ck_assert_ptr_nonnull(al);
    double lim = strtod(al + strlen("allowed <= "), NULL);
    ck_assert(lim > 0 && lim < 1e-2);
    ck_assert_int_eq(eeh_params_set_number(p, "solver.dt", 1.01 * lim, &err), EEH_OK);
    ck_assert_int_eq(plan(p, &pl, &err), EEH_E_INPUT);
    ck_assert_int_eq(eeh_params_set_number(p, "solver.dt", 0.99 * lim, &err), EEH_OK);
    ck_assert_msg(plan(p, &pl, &err) == EEH_OK, "%s", err.msg);
    return lim;
}

START_TEST(limits_are_the_stated_ones)
{
    eeh_params p;
    /* the default problem: the wheelset on its contact spring, 201.1 Hz */
    eeh_params_default(&p);
    double lim = limit_is_exact(&p, "contact spring");
    ck_assert_double_eq_tol(lim / (1 / (12 * 201.1)), 1, 1e-3);
    /* a 0.1 m harmonic at 300 km/h: 833 Hz */
    eeh_params_default(&p);
    SET(&p, "irregularity.kind", "harmonic");
    SET(&p, "irregularity.wavelength", "0.1");
    lim = limit_is_exact(&p, "irregularity.wavelength = 0.1 m");
    ck_assert_double_eq_tol(lim / (0.1 / (12 * 83.3333333333)), 1, 1e-3);
    /* support passing at 300 km/h on 0.1 m bays (833 Hz) */
    eeh_params_default(&p);
    SET(&p, "track.spacing", "0.1");
    SET(&p, "observe.offset", "0.05");
    limit_is_exact(&p, "support passing");
    /* a lever at 325 Hz (EI = 1e6: above the contact frequency, below 5 x) */
    eeh_params_default(&p);
    SET(&p, "lever.EI", "1e6");
    lim = limit_is_exact(&p, "lever");
    eeh_run_plan pl;
    eeh_error err = {0};
    ck_assert(plan(&p, &pl, &err) == EEH_OK);
    ck_assert(!pl.lever_stiff);
    ck_assert_double_eq_tol(lim / (1 / (12 * pl.f_lever)), 1, 1e-3);
    /* a rigid lever (rigid_t10: EI = 1e9, f1 = 230 kHz) follows the rail:
     * not checked, the contact frequency binds */
    SET(&p, "lever.EI", "1e9");
    SET(&p, "solver.dt", "1e-4");
    ck_assert(plan(&p, &pl, &err) == EEH_OK);
    ck_assert(pl.lever_stiff);
}
END_TEST

static void evaluate(const eeh_params *p, eeh_summary *s)
{
    eeh_evaluator *ev = NULL;
    eeh_error err = {0};
    ck_assert(eeh_evaluator_create(&ev, &err) == EEH_OK);
    ck_assert_msg(eeh_evaluate(ev, p, NULL, s, &err) == EEH_OK, "%s", err.msg);
    eeh_evaluator_destroy(ev);
}

/* (c) at the limit the figures are within 1 % of a fine step */
START_TEST(limit_is_converged)
{
    eeh_params p;
    eeh_params_default(&p);
    eeh_run_plan pl;
    eeh_error err = {0};
    ck_assert(plan(&p, &pl, &err) == EEH_OK);
    eeh_summary fine, lim;
    SET(&p, "solver.dt", "5e-5");
    evaluate(&p, &fine);
    ck_assert_int_eq(eeh_params_set_number(&p, "solver.dt", pl.dt_max, &err), EEH_OK);
    evaluate(&p, &lim);
    const char *name[4] = {"paf", "power_mean", "force_max", "rail_vel_rms"};
    for (int k = 0; k < 4; k++) {
        double a, b;
        eeh_summary_get(&lim, name[k], &a, NULL);
        eeh_summary_get(&fine, name[k], &b, NULL);
        printf("dt = %.4g s: %s %+.3f %% of dt = 5e-5 s\n", pl.dt_max, name[k], 100 * (a / b - 1));
        ck_assert_msg(fabs(a / b - 1) < 0.01, "%s at the dt limit: %+.3f %%", name[k], 100 * (a / b - 1));
    }
}
END_TEST

/* (d) loss of contact */
START_TEST(loss_of_contact_is_invalid)
{
    eeh_params p;
    eeh_params_default(&p);
    SET(&p, "irregularity.kind", "harmonic");
    SET(&p, "irregularity.wavelength", "0.1");
    SET(&p, "irregularity.amplitude", "0.1");
    eeh_summary s;
    evaluate(&p, &s);
    ck_assert_double_eq(s.contact_lost, 1);
    ck_assert_int_eq(eeh_summary_valid(&s), 0);
    char w[4][EEH_WARNING_LEN];
    ck_assert_uint_eq(eeh_summary_warnings(&s, w, 4), 1);
    ck_assert_msg(strstr(w[0], "contact lost"), "%s", w[0]);
    /* the default problem keeps contact */
    eeh_params_default(&p);
    evaluate(&p, &s);
    ck_assert_double_eq(s.contact_lost, 0);
    ck_assert_double_eq(s.companion_contact_lost, 0);
    ck_assert_int_eq(eeh_summary_valid(&s), 1);
    ck_assert_uint_eq(eeh_summary_warnings(&s, w, 4), 0);
}
END_TEST

START_TEST(cli_reports_invalid_runs)
{
    const char *cwd = tmp_path("airborne");
    remove_tree(cwd);
    run_result r = run_eeh(cwd, NULL, "simulate", "--quiet", "--set", "irregularity.kind=harmonic", "--set",
                           "irregularity.wavelength=0.1", "--set", "irregularity.amplitude=0.1", "--set",
                           "eeh.mount=none", "--out", "out", NULL);
    ck_assert_int_eq(r.code, 0);
    ck_assert_msg(strncmp(r.err, "eeh: warning: contact lost", 26) == 0, "%s", r.err);
    ck_assert_ptr_eq(strchr(r.err, '\n'), r.err + strlen(r.err) - 1); /* one line */
    run_free(&r);
    char path[4400];
    snprintf(path, sizeof path, "%s/out/summary.json", cwd);
    json_error_t je;
    json_t *doc = json_load_file(path, 0, &je);
    ck_assert_msg(doc, "%s", je.text);
    ck_assert(json_is_false(json_object_get(doc, "valid")));
    ck_assert_int_eq(json_array_size(json_object_get(doc, "warnings")), 1);
    json_decref(doc);
    /* dt = 0.01: refused, nothing written */
    remove_tree(cwd);
    r = run_eeh(cwd, NULL, "simulate", "--set", "solver.dt=0.01", "--out", "out", NULL);
    ck_assert_int_eq(r.code, 2);
    one_line_error(&r, "key 'solver.dt' = 0.01 s");
    ck_assert_msg(strstr(r.err, "allowed <= 0.0004145 s"), "%s", r.err);
    ck_assert_int_eq(dir_entries(cwd), 0);
    run_free(&r);
    /* a valid run: valid true, no warnings, nothing on stderr */
    remove_tree(cwd);
    r = run_eeh(cwd, NULL, "simulate", "--quiet", "--set", "eeh.mount=none", "--out", "out", NULL);
    ck_assert_int_eq(r.code, 0);
    ck_assert_str_eq(r.err, "");
    run_free(&r);
    doc = json_load_file(path, 0, &je);
    ck_assert(json_is_true(json_object_get(doc, "valid")));
    ck_assert_int_eq(json_array_size(json_object_get(doc, "warnings")), 0);
    json_decref(doc);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("resolution");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, committed_problems_pass);
    tcase_add_test(tc, limits_are_the_stated_ones);
    tcase_add_test(tc, limit_is_converged);
    tcase_add_test(tc, loss_of_contact_is_invalid);
    tcase_add_test(tc, cli_reports_invalid_runs);
    suite_add_tcase(s, tc);
    return eeht_run_suite(s);
}

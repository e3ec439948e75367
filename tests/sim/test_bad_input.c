/* test_bad_input.c: the simulator refuses bad input with one-line messages
 * that name the key and what is allowed (issue 2, "Bad input"):
 * - a Newmark step beyond the stability limit of a conditionally stable
 *   scheme (solver.beta < gamma / 2), while a step just inside it runs;
 * - non-finite numbers, refused by the registry for real and integer keys;
 * - an observation point not inside the first bay (observe.offset >=
 *   track.spacing), refused before any work is done. */
#include "testutil.h"

static void assert_one_line(const eeh_error *e)
{
    ck_assert(e->msg[0] != '\0');
    ck_assert_ptr_null(strchr(e->msg, '\n'));
}

static void short_run(eeh_params *p)
{
    eeh_params_default(p);
    SET(p, "eeh.mount", "none");
    SET(p, "irregularity.kind", "harmonic");
    SET(p, "solver.duration", "0.01");
}

START_TEST(unstable_time_step_refused)
{
    eeh_params p;
    short_run(&p);
    SET(&p, "solver.beta", "0.05");
    SET(&p, "solver.dt", "1e-4");
    eeh_summary s;
    eeh_error err = {0};
    eeh_trace tr = {0};
    ck_assert_int_eq(eeh_run(&p, &tr, &s, &err), EEH_E_INPUT);
    printf("refused: %s\n", err.msg);
    assert_one_line(&err);
    ck_assert_ptr_nonnull(strstr(err.msg, "solver.dt"));
    ck_assert_ptr_nonnull(strstr(err.msg, "too large"));
    const char *al = strstr(err.msg, "allowed <= ");
    ck_assert_ptr_nonnull(al);
    ck_assert_uint_eq(tr.n_samples, 0); /* refused before integrating */
    eeh_trace_destroy(&tr);

    /* 98 % of the stated limit runs and stays bounded: the limit is not
     * over-stated (the power-iteration estimate of w_max is from below) */
    double lim = strtod(al + strlen("allowed <= "), NULL);
    ck_assert(lim > 0 && lim < 1e-4);
    ck_assert_int_eq(eeh_params_set_number(&p, "solver.dt", 0.98 * lim, &err), EEH_OK);
    ck_assert_msg(eeh_run(&p, NULL, &s, &err) == EEH_OK, "dt = %g: %s", 0.98 * lim, err.msg);
    ck_assert(isfinite(s.rail_vel_rms) && s.rail_vel_rms < 1.0);

    /* the same step with the default average acceleration is fine */
    SET(&p, "solver.beta", "0.25");
    SET(&p, "solver.dt", "1e-4");
    ck_assert_msg(eeh_run(&p, NULL, &s, &err) == EEH_OK, "%s", err.msg);
}
END_TEST

START_TEST(non_finite_values_refused)
{
    eeh_params p;
    eeh_params_default(&p);
    const char *bad[] = {"nan", "inf", "-inf", "infinity", "1e400", "NaN"};
    const char *keys[] = {"solver.dt", "vehicle.speed", "track.pad_k", "track.elements_per_bay"};
    for (size_t k = 0; k < sizeof keys / sizeof *keys; k++)
        for (size_t i = 0; i < sizeof bad / sizeof *bad; i++) {
            eeh_error err = {0};
            ck_assert_msg(eeh_params_set(&p, keys[k], bad[i], &err) == EEH_E_INPUT, "%s = %s accepted", keys[k],
                          bad[i]);
            assert_one_line(&err);
            ck_assert_msg(strstr(err.msg, keys[k]) != NULL, "message does not name the key: %s", err.msg);
        }
    eeh_error err = {0};
    ck_assert_int_eq(eeh_params_set_number(&p, "solver.dt", NAN, &err), EEH_E_INPUT);
    ck_assert_ptr_nonnull(strstr(err.msg, "solver.dt"));
    ck_assert_int_eq(eeh_params_set_number(&p, "solver.dt", INFINITY, &err), EEH_E_INPUT);
    ck_assert_int_eq(eeh_params_set_number(&p, "track.layers", NAN, &err), EEH_E_INPUT);
    /* the refused sets left the defaults in place */
    eeh_params d;
    eeh_params_default(&d);
    ck_assert_double_eq(p.dt, d.dt);
    ck_assert_double_eq(p.speed, d.speed);
    ck_assert_int_eq(p.layers, d.layers);
}
END_TEST

START_TEST(observation_offset_outside_bay_refused)
{
    const char *offs[] = {"0.6", "0.7", "4"};
    for (size_t i = 0; i < sizeof offs / sizeof *offs; i++) {
        eeh_params p;
        short_run(&p);
        SET(&p, "observe.offset", offs[i]); /* within the key's own range; the check is against track.spacing */
        eeh_summary s;
        eeh_error err = {0};
        eeh_trace tr = {0};
        ck_assert_int_eq(eeh_run(&p, &tr, &s, &err), EEH_E_INPUT);
        assert_one_line(&err);
        ck_assert_ptr_nonnull(strstr(err.msg, "observe.offset"));
        ck_assert_ptr_nonnull(strstr(err.msg, "track.spacing"));
        ck_assert_uint_eq(tr.n_samples, 0);
        eeh_trace_destroy(&tr);
        if (i == 0) printf("refused: %s\n", err.msg);
    }
    /* just inside the bay is accepted, and a rail node sits at the point -
     * also with a solver.duration (0.01 s) far shorter than the travel
     * (regression: the mesh used to end 2 m before the observation point,
     * which then silently read the rail's last node) */
    eeh_params p;
    short_run(&p);
    SET(&p, "observe.offset", "0.59");
    eeh_model *m = NULL;
    eeh_error err = {0};
    ck_assert_msg(eeh_model_create(&p, &m, &err) == EEH_OK, "%s", err.msg);
    ck_assert(fabs(m->node_x[m->obs_node] - 0.59) < 1e-12);
    eeh_model_destroy(m);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("bad_input");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, unstable_time_step_refused);
    tcase_add_test(tc, non_finite_values_refused);
    tcase_add_test(tc, observation_offset_outside_bay_refused);
    suite_add_tcase(s, tc);
    return eeht_run_suite(s);
}

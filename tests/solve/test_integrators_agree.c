/* test_integrators_agree.c: verification test 4 (issue 2) - Newmark-beta
 * (average acceleration) and SUNDIALS CVODE, both consuming the same
 * assembled model, agree on the default problem.
 *
 * Reference: each integrator against the other (they share nothing beyond
 * the model and the contact law: Newmark's contact-flexibility solve vs
 * CVODE's BDF/Newton iteration).
 * Tolerances (issue 2): every wheel-rail force sample within 1 % of the
 * static wheel load P0; the rail velocity rms at the observation point
 * within 1 %. Both traces are sampled at the same times (CVODE outputs every
 * solver.dt).
 * Measured (CVODE BDF order <= 2, rtol 1e-4, main at 44f3f0f):
 * max |F_newmark - F_cvode| = 557 N = 0.996 % of P0 at t = 1.3 ms, in the
 * start-up transient of the moving car (it starts from the static
 * equilibrium at full speed); that is Newmark's own time-step error at
 * dt = 1e-4 s (Newmark at 1e-4 vs 1e-5 s: 550 N there). Inside the window
 * 39 N = 0.07 %; rail velocity rms +0.018 %. CVODE 11166 steps, 4.4 s.
 * A 2-car train, 0.15 s (CVODE's contact Woodbury banded between the cars,
 * solve/flex.h; h10cvode): 119.7 N = 0.214 % of P0 at t = 1.4 ms (the
 * start-up transient again), rail velocity rms +0.0047 %; 6491 CVODE steps.
 * (The one-car run measured 119.9 N = 0.214 % and +0.017 % on the same build.) */
#include "testutil.h"

static void problem(eeh_params *p, const char *integrator, const char *cars, const char *duration)
{
    eeh_params_default(p);
    SET(p, "eeh.mount", "none");
    SET(p, "solver.integrator", integrator);
    SET(p, "vehicle.cars", cars);
    SET(p, "solver.duration", duration);
    /* irregularity: the default (German low interference, 1-80 m, fixed seed) */
}

/* Newmark vs CVODE on the problem: every wheel's force within 1 % of P0 at
 * every sample, the rail velocity rms within 1 %. */
static void agree(const char *cars, const char *duration)
{
    eeh_params pn, pc;
    problem(&pn, "newmark", cars, duration);
    problem(&pc, "cvode", cars, duration);
    eeh_trace tn = {0}, tc = {0};
    eeh_summary sn, sc;
    eeh_error err = {0};
    ck_assert_msg(eeh_run(&pn, &tn, &sn, &err) == EEH_OK, "newmark: %s", err.msg);
    ck_assert_msg(eeh_run(&pc, &tc, &sc, &err) == EEH_OK, "cvode: %s", err.msg);
    ck_assert_uint_eq(tn.n_samples, tc.n_samples);
    ck_assert_uint_eq(tn.n_channels, tc.n_channels);
    int ct = eeh_trace_channel(&tn, "t");
    double P0 = sn.static_wheel_load, worst = 0, tworst = 0;
    int wworst = 0, nw = 4 * pn.cars;
    for (size_t i = 0; i < tn.n_samples; i++) {
        ck_assert(fabs(eeh_trace_at(&tn, i, ct) - eeh_trace_at(&tc, i, ct)) < 1e-9);
        for (int w = 0; w < nw; w++) {
            char name[16];
            snprintf(name, sizeof name, "F_w%d", w + 1);
            int c = eeh_trace_channel(&tn, name);
            ck_assert_int_ge(c, 0);
            double d = fabs(eeh_trace_at(&tn, i, c) - eeh_trace_at(&tc, i, c));
            if (d > worst) {
                worst = d;
                tworst = eeh_trace_at(&tn, i, ct);
                wworst = w + 1;
            }
        }
    }
    double dv = sc.rail_vel_rms / sn.rail_vel_rms - 1;
    printf("%s car(s): max |F_newmark - F_cvode| = %.2f N = %.4f %% of P0 (wheel %d, t = %.4f s); v_rms %.6e vs "
           "%.6e m/s (%+.4f %%); F_max %.1f vs %.1f N; steps %g vs %g; wall %.3f vs %.3f s\n",
           cars, worst, 100 * worst / P0, wworst, tworst, sn.rail_vel_rms, sc.rail_vel_rms, 100 * dv, sn.force_max,
           sc.force_max, sn.steps, sc.steps, sn.wall_time, sc.wall_time);
    ck_assert_msg(worst <= 0.01 * P0, "wheel-rail forces differ by %g N (P0 = %g N)", worst, P0);
    ck_assert_msg(fabs(dv) < 0.01, "rail velocity rms differs by %.3f %%", 100 * dv);
    eeh_trace_destroy(&tn);
    eeh_trace_destroy(&tc);
}

START_TEST(newmark_and_cvode_agree) { agree("1", "0"); }
END_TEST

/* A 2-car train (8 wheels: CVODE's contact Woodbury update banded between
 * the cars, solve/flex.h), 0.15 s: the same tolerances. */
START_TEST(newmark_and_cvode_agree_train) { agree("2", "0.15"); }
END_TEST

/* The rail acceleration at the observation point, converged in solver.dt:
 * CVODE at the default dt = 1e-4 s against CVODE at 2.5e-5 s (the
 * reference: a convergence study; 5e-5 s gives the same to 0.2 %),
 * rail_acc_max and rail_acc_rms within 2 % and 1 %. Measured (main at
 * 0294316 with this fix): max 15.568 / 15.549 / 15.581 m/s^2 and rms
 * 4.4685 / 4.4652 / 4.4643 m/s^2 at 1e-4 / 5e-5 / 2.5e-5 s. Before the
 * fix (accelerations from the right-hand side at CVODE's interpolated
 * output state, solve/cvode.c) one sample read 28.2 m/s^2 at 1e-4 s.
 * Newmark (average acceleration) is pinned too, with what it is known to
 * carry: an odd-even oscillation of its accelerations at the step's
 * Nyquist frequency, which puts its rms at 1e-4 s 1.3 % and its max 6.6 %
 * above the converged values (max 16.60 / 16.19 / 16.09 m/s^2 at the
 * three dt: it converges slowly); tolerances 2 % and 8 %. */
static void acc_run(const char *integrator, const char *dt, eeh_summary *s)
{
    eeh_params p;
    problem(&p, integrator, "1", "0");
    SET(&p, "solver.dt", dt);
    eeh_error err = {0};
    ck_assert_msg(eeh_run(&p, NULL, s, &err) == EEH_OK, "%s at dt %s: %s", integrator, dt, err.msg);
}

START_TEST(rail_acceleration_converged)
{
    eeh_summary c1, cf, n1;
    acc_run("cvode", "1e-4", &c1);
    acc_run("cvode", "2.5e-5", &cf);
    acc_run("newmark", "1e-4", &n1);
    printf("rail acceleration: max %.4f (cvode 1e-4), %.4f (cvode 2.5e-5), %.4f (newmark 1e-4) m/s^2; rms %.4f, "
           "%.4f, %.4f m/s^2\n",
           c1.rail_acc_max, cf.rail_acc_max, n1.rail_acc_max, c1.rail_acc_rms, cf.rail_acc_rms, n1.rail_acc_rms);
    ck_assert_double_eq_tol(c1.rail_acc_max / cf.rail_acc_max, 1.0, 0.02);
    ck_assert_double_eq_tol(c1.rail_acc_rms / cf.rail_acc_rms, 1.0, 0.01);
    ck_assert_double_eq_tol(n1.rail_acc_rms / cf.rail_acc_rms, 1.0, 0.02);
    ck_assert_double_eq_tol(n1.rail_acc_max / cf.rail_acc_max, 1.0, 0.08);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("integrators_agree");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, newmark_and_cvode_agree);
    tcase_add_test(tc, newmark_and_cvode_agree_train);
    tcase_add_test(tc, rail_acceleration_converged);
    suite_add_tcase(s, tc);
    return eeht_run_suite(s);
}

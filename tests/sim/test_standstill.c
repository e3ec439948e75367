/* test_standstill.c: verification test 2 (issue 2) - the default car standing
 * still (speed 0, 1.5 s, no irregularity, no harvester, default slab track).
 *
 * Reference: the weight shares of the half car (track-parameters.md: Table 2
 * is a full car; the model runs half of it on one rail). Per rail: car body
 * M_c/2 on two bogies, each bogie (M_t/2 plus its body share) on two wheels,
 * plus the wheel's own M_w/2:
 *     P = g (M_c/2 / 4 + M_t/2 / 2 + M_w/2)
 *       = 9.81 (17000/4 + 1500/2 + 700) = 9.81 x 5700 = 55917 N.
 * Body on two secondary springs and each bogie on two wheels are statically
 * determinate, so this holds on any track stiffness.
 * Tolerances: wheel loads 0.1 % of P at every sample (issue 2); drift: every
 * DOF (car body included) within 1e-9 of the rail's static deflection at the
 * observation point (0.4 mm, so 4e-13 m; measured 2e-14 m) and every wheel load
 * within 1e-9 P over the run - the run starts from the static solution
 * (Newton to 1e-13), so anything larger is a start-up or integrator error. */
#include "solve/integrator.h"
#include "testutil.h"

typedef struct {
    const double *q0;
    size_t n;
    double P0[4];
    double dq, dP, Pdev; /* max |q - q0|, max |P - P0|, max |P - P_ref| */
    double Pref;
    size_t samples;
} drift_obs;

static int sample(void *ctx, double t, const double *q, const double *v, const double *a, const double *P,
                  const eeh_cgeom *g)
{
    (void)t, (void)v, (void)a, (void)g;
    drift_obs *o = ctx;
    for (size_t i = 0; i < o->n; i++)
        if (fabs(q[i] - o->q0[i]) > o->dq) o->dq = fabs(q[i] - o->q0[i]);
    for (int w = 0; w < 4; w++) {
        if (fabs(P[w] - o->P0[w]) > o->dP) o->dP = fabs(P[w] - o->P0[w]);
        if (fabs(P[w] - o->Pref) > o->Pdev) o->Pdev = fabs(P[w] - o->Pref);
    }
    o->samples++;
    return 0;
}

static void standstill_params(eeh_params *p)
{
    eeht_params_track(p);
    SET(p, "vehicle.speed", "0");
    SET(p, "solver.duration", "1.5");
}

/* _i = 0: linear contact (default); 1: nonlinear Hertz law (the static
 * Newton iteration and the contact Newton in every step are exercised). */
START_TEST(wheel_loads_are_weight_shares_without_drift)
{
    /* Table 2 values written out, so a changed default is caught too. */
    const double g = 9.81, Mc = 34000, Mt = 3000, Mw = 1400;
    const double Pref = g * (0.5 * Mc / 4 + 0.5 * Mt / 2 + 0.5 * Mw);
    eeh_params p;
    standstill_params(&p);
    SET(&p, "contact.law", _i == 0 ? "linear" : "hertz");
    eeh_error err = {0};
    eeh_model *m = NULL;
    ck_assert_msg(eeh_model_create(&p, &m, &err) == EEH_OK, "%s", err.msg);
    ck_assert_int_eq(m->n_wheels, 4);
    ck_assert_msg(fabs(m->P0 / Pref - 1) < 1e-12, "model static wheel load %g N, expected %g N", m->P0, Pref);
    double *q0 = malloc(m->n * sizeof *q0), P0[4];
    ck_assert_msg(eeh_model_static(m, q0, P0, &err) == EEH_OK, "%s", err.msg);
    double qmax = eeh_model_obs(m, q0); /* rail static deflection under wheel 1 */
    ck_assert(qmax > 1e-4);
    for (int w = 0; w < 4; w++)
        ck_assert_msg(fabs(P0[w] / Pref - 1) < 1e-3, "static load of wheel %d: %.3f N, weight share %.3f N", w + 1,
                      P0[w], Pref);
    drift_obs o = {.q0 = q0, .n = m->n, .Pref = Pref};
    memcpy(o.P0, P0, sizeof o.P0);
    eeh_observer obs = {&o, sample};
    size_t steps = 0;
    ck_assert_msg(eeh_newmark_run(m, q0, NULL, P0, &obs, &steps, &err) == EEH_OK, "%s", err.msg);
    printf("%s: P_ref %.3f N; static P = %.6f %.6f %.6f %.6f N; over %zu steps: max |dq| = %.3g m (rail static %.3g m), "
           "max |dP| = %.3g N, max |P - P_ref| / P_ref = %.3g\n",
           p.contact_law == EEH_CONTACT_HERTZ ? "hertz" : "linear", Pref, P0[0], P0[1], P0[2], P0[3], steps, o.dq, qmax, o.dP, o.Pdev / Pref);
    ck_assert_uint_eq(o.samples, steps + 1);
    ck_assert_msg(o.Pdev <= 1e-3 * Pref, "wheel load off the weight share by %g N", o.Pdev);
    ck_assert_msg(o.dq <= 1e-9 * qmax, "displacement drift %g m", o.dq);
    ck_assert_msg(o.dP <= 1e-9 * Pref, "wheel load drift %g N", o.dP);
    free(q0);
    eeh_model_destroy(m);
}
END_TEST

START_TEST(summary_of_standstill_run)
{
    /* The same through eeh_run: window max/min force within 0.1 % of the
     * weight share, and the rail at the observation point (under wheel 1)
     * does not move (velocity rms below 1e-9 m/s). */
    eeh_params p;
    standstill_params(&p);
    const double Pref = 9.81 * 5700.0;
    eeh_summary s;
    eeh_error err = {0};
    ck_assert_msg(eeh_run(&p, NULL, &s, &err) == EEH_OK, "%s", err.msg);
    printf("summary: static %.3f N, max %.6f N, min %.6f N, v_rms %.3g m/s, lost %g\n", s.static_wheel_load,
           s.force_max, s.force_min, s.rail_vel_rms, s.contact_lost);
    ck_assert(fabs(s.static_wheel_load / Pref - 1) < 1e-3);
    ck_assert(fabs(s.force_max / Pref - 1) < 1e-3);
    ck_assert(fabs(s.force_min / Pref - 1) < 1e-3);
    ck_assert(s.rail_vel_rms < 1e-9);
    ck_assert(s.contact_lost == 0);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("standstill");
    TCase *tc = tcase_create("core");
    tcase_add_loop_test(tc, wheel_loads_are_weight_shares_without_drift, 0, 2);
    tcase_add_test(tc, summary_of_standstill_run);
    suite_add_tcase(s, tc);
    return eeht_run_suite(s);
}

/* test_convergence.c: verification test 5 (issue 2) - the default settings
 * are converged: halving solver.dt (1e-4 -> 5e-5 s), doubling
 * track.elements_per_bay (4 -> 8) and doubling track.end_margin (6 -> 12 m)
 * each change the observation-point rail velocity rms and the max wheel-rail
 * force (window figures) by less than 1 %.
 *
 * Reference: the refined run itself (a Richardson-style self-convergence
 * check). Tolerance: 1 % (issue 2), not loosened.
 * Problems: (a) the default problem itself (car at 300 km/h on the slab
 * track, Newmark, German low-interference irregularity 1-80 m, fixed seed;
 * eeh.mount = none); (b) the same with a harmonic irregularity, wavelength
 * 2 m (41.7 Hz), amplitude 0.5 mm: a severe short-wave excitation (force
 * 14-96 kN) that exercises the rail mesh and time step harder.
 * Measured (v_rms / F_max): (a) dt/2 -0.007 % / -0.000 %, elements x2
 * +0.005 % / -0.035 %, margin x2 < 0.001 %; (b) dt/2 -0.006 % / -0.004 %,
 * elements x2 +0.005 % / +0.032 %, margin x2 < 0.001 %. */
#include "testutil.h"

/* _i = 0: the default problem; 1: harmonic 2 m, 0.5 mm */
static void problem(eeh_params *p, int which)
{
    eeh_params_default(p);
    SET(p, "eeh.mount", "none");
    if (which == 1) {
        SET(p, "irregularity.kind", "harmonic");
        SET(p, "irregularity.wavelength", "2");
        SET(p, "irregularity.amplitude", "5e-4");
    }
}

static void run(const eeh_params *p, eeh_summary *s)
{
    eeh_error err = {0};
    ck_assert_msg(eeh_run(p, NULL, s, &err) == EEH_OK, "%s", err.msg);
    ck_assert(isfinite(s->rail_vel_rms) && s->rail_vel_rms > 0);
}

START_TEST(defaults_are_converged)
{
    eeh_params p;
    problem(&p, _i);
    /* the defaults this test certifies */
    ck_assert_double_eq(p.dt, 1e-4);
    ck_assert_int_eq(p.elements_per_bay, 4);
    ck_assert_double_eq(p.end_margin, 6.0);
    eeh_summary base;
    run(&p, &base);
    printf("%s problem\n", _i == 0 ? "default" : "harmonic 2 m, 0.5 mm");
    printf("base: v_rms %.6e m/s, F_max %.1f N, F_min %.1f N\n", base.rail_vel_rms, base.force_max, base.force_min);
    const char *var[3][2] = {{"solver.dt", "5e-5"}, {"track.elements_per_bay", "8"}, {"track.end_margin", "12"}};
    for (int i = 0; i < 3; i++) {
        eeh_params q;
        problem(&q, _i);
        SET(&q, var[i][0], var[i][1]);
        eeh_summary s;
        run(&q, &s);
        double dv = s.rail_vel_rms / base.rail_vel_rms - 1, df = s.force_max / base.force_max - 1;
        printf("%s = %s: v_rms %.6e m/s (%+.4f %%), F_max %.1f N (%+.4f %%)\n", var[i][0], var[i][1], s.rail_vel_rms,
               100 * dv, s.force_max, 100 * df);
        ck_assert_msg(fabs(dv) < 0.01, "%s = %s changes the rail velocity rms by %.3f %%", var[i][0], var[i][1],
                      100 * dv);
        ck_assert_msg(fabs(df) < 0.01, "%s = %s changes the max wheel-rail force by %.3f %%", var[i][0], var[i][1],
                      100 * df);
    }
}
END_TEST

int main(void)
{
    Suite *s = suite_create("convergence");
    TCase *tc = tcase_create("core");
    tcase_add_loop_test(tc, defaults_are_converged, 0, 2);
    suite_add_tcase(s, tc);
    return eeht_run_suite(s);
}

/* test_elements_per_bay.c: every allowed track.elements_per_bay works, and
 * the results converge with it (issue 7, item 4).
 *
 * Before the fix, values 31-40 always failed with "static solve did not
 * converge": the static solve's Newton increment test (1e-13 x max|q|) sat
 * below the rounding floor of the increment once the rail elements got
 * short. The static solve now tests the componentwise relative residual
 * (src/model/static.c).
 *
 * (a) eeh_modes for every allowed value (read from the registry, so a wider
 *     range is covered automatically): the static point stiffness under a
 *     load at the observation point is the same for every mesh, because
 *     Hermite beam elements are exact at the nodes for nodal loads (the
 *     observation point is always a node). Reference: the coarsest mesh.
 *     Tolerance 1e-8 relative (measured: 2.6e-10 at 40 elements, rounding
 *     in the stiffer short elements).
 * (b) eeh_evaluate (lever, its PAF reference and no-EEH companion runs) of a
 *     cheap problem for every allowed value: one wheelset, a 0.5 m / 20 um
 *     harmonic irregularity (166.7 Hz at 300 km/h, a short wave that
 *     exercises the rail mesh), 1 m run-in and window margins, 360 steps.
 *     Reference: the finest mesh (self-convergence). Tolerances: every value
 *     within 1 % of the finest in the PAF, the max wheel-rail force and the
 *     rail velocity rms, and within 0.2 % from 4 elements (the default) up;
 *     measured: worst 0.46 % (PAF, 1 element), 0.07 % from 4 up. A jump of a
 *     failed or half-converged static start would show here. */
#include "eeh/evaluate.h"
#include "eeh/modes.h"
#include "testutil.h"

static const eeh_param_info *epb_range(void)
{
    const eeh_param_info *in = eeh_param_find("track.elements_per_bay");
    ck_assert_ptr_nonnull(in);
    ck_assert(in->lo >= 1 && in->hi >= in->lo);
    return in;
}

START_TEST(modes_for_every_value)
{
    const eeh_param_info *in = epb_range();
    double k_ref = NAN;
    for (int e = (int)in->lo; e <= (int)in->hi; e++) {
        eeh_params p;
        eeh_params_default(&p);
        char v[16];
        snprintf(v, sizeof v, "%d", e);
        SET(&p, "track.elements_per_bay", v);
        eeh_modes_report r;
        eeh_error err = {0};
        ck_assert_msg(eeh_modes(&p, &r, &err) == EEH_OK, "elements_per_bay = %d: %s", e, err.msg);
        if (e == (int)in->lo) k_ref = r.point_stiffness;
        double d = r.point_stiffness / k_ref - 1;
        ck_assert_msg(fabs(d) < 1e-8, "elements_per_bay = %d: point stiffness %.10g vs %.10g (%.2e)", e,
                      r.point_stiffness, k_ref, d);
    }
}
END_TEST

typedef struct fig {
    double paf, force_max, rail_vel_rms;
} fig;

static fig run(int e)
{
    eeh_params p;
    eeh_params_default(&p);
    SET(&p, "vehicle.kind", "wheelset");
    SET(&p, "observe.run_in", "1");
    SET(&p, "observe.window_margin", "1");
    SET(&p, "irregularity.kind", "harmonic");
    SET(&p, "irregularity.wavelength", "0.5");
    SET(&p, "irregularity.amplitude", "2e-5");
    char v[16];
    snprintf(v, sizeof v, "%d", e);
    SET(&p, "track.elements_per_bay", v);
    eeh_evaluator *ev = NULL;
    eeh_error err = {0};
    ck_assert(eeh_evaluator_create(&ev, &err) == EEH_OK);
    eeh_summary s;
    ck_assert_msg(eeh_evaluate(ev, &p, NULL, &s, &err) == EEH_OK, "elements_per_bay = %d: %s", e, err.msg);
    eeh_evaluator_destroy(ev);
    fig f = {s.paf, s.force_max, s.rail_vel_rms};
    ck_assert_msg(isfinite(f.paf) && isfinite(f.force_max) && isfinite(f.rail_vel_rms), "elements_per_bay = %d", e);
    return f;
}

START_TEST(runs_converge_for_every_value)
{
    const eeh_param_info *in = epb_range();
    int lo = (int)in->lo, hi = (int)in->hi;
    fig ref = run(hi);
    double worst = 0, worst4 = 0;
    for (int e = lo; e < hi; e++) {
        fig f = run(e);
        double d[3] = {f.paf / ref.paf - 1, f.force_max / ref.force_max - 1, f.rail_vel_rms / ref.rail_vel_rms - 1};
        static const char *const name[3] = {"paf", "force_max", "rail_vel_rms"};
        for (int k = 0; k < 3; k++) {
            double lim = e >= 4 ? 0.002 : 0.01;
            ck_assert_msg(fabs(d[k]) <= lim, "elements_per_bay = %d: %s differs from %d elements by %.3f %% (> %g %%)",
                          e, name[k], hi, 100 * d[k], 100 * lim);
            if (fabs(d[k]) > worst) worst = fabs(d[k]);
            if (e >= 4 && fabs(d[k]) > worst4) worst4 = fabs(d[k]);
        }
    }
    printf("elements_per_bay %d..%d: worst deviation from %d elements %.3f %% (from 4 up: %.3f %%)\n", lo, hi, hi,
           100 * worst, 100 * worst4);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("elements_per_bay");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, modes_for_every_value);
    tcase_add_test(tc, runs_converge_for_every_value);
    suite_add_tcase(s, tc);
    return eeht_run_suite(s);
}

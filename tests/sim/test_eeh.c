/* test_eeh.c: the EEH evaluation: rigid-lever limit, physical vs equivalent
 * harvester, one-way vs two-way coupling. Irregularity none throughout (the
 * figures pinned here must not move when the irregularity module lands). */
#include <check.h>
#include <math.h>
#include <stdio.h>

#include "eeh/evaluate.h"
#include "eeh/sim.h"
#include "testutil.h"

static void base(eeh_params *p)
{
    eeh_params_default(p);
    p->irr_kind = EEH_IRR_NONE;
}

START_TEST(rigid_limit)
{
    /* Reference: a rigid lever turns the rail's velocity relative to the
     * hinge into r_l times it at the far end, so PAF = r_l^2 (paper Sec. 4.1,
     * T10), while the lever barely loads the rail. EI = 1e9 N m^2 and
     * m_l = 1e-3 kg/m make it rigid and massless; C_l = 1 N s/m keeps
     * r_l^2 C_l <= 100 N s/m, far below the rail's point impedance
     * (~1e5 N s/m), so the rail motion is the same with and without it.
     * Tolerance 1 % (issue 3, verification 1). Four constant moving loads
     * instead of the car: cheaper, and the claim does not depend on the
     * vehicle. */
    const double ratios[3] = {2.0, 5.0, 10.0};
    eeh_evaluator *ev;
    eeh_error err = {0};
    ck_assert_int_eq(eeh_evaluator_create(&ev, &err), EEH_OK);
    for (int i = 0; i < 3; i++) {
        eeh_params p;
        base(&p);
        p.vehicle_kind = EEH_VEH_LOADS;
        p.lever_ratio = ratios[i];
        p.lever_EI = 1e9;
        p.lever_mass = 1e-3;
        p.Cl = 1.0;
        eeh_summary s;
        ck_assert_msg(eeh_evaluate(ev, &p, NULL, &s, &err) == EEH_OK, "%s", err.msg);
        printf("rigid limit r_l = %g: PAF %.6g (r_l^2 = %g, %.3g %%), lever f1 %.4g Hz\n", ratios[i], s.paf, s.paf_rigid,
               100 * (s.paf / s.paf_rigid - 1), s.lever_f1);
        ck_assert_double_eq(s.paf_rigid, ratios[i] * ratios[i]);
        ck_assert_double_le(fabs(s.paf / s.paf_rigid - 1), 0.01);
    }
    eeh_evaluator_destroy(ev);
}
END_TEST

START_TEST(physical_harvester_equals_its_Cl)
{
    /* Reference: with L = 0 the transducer IS the damper C_l = (B l)^2 /
     * (R_i + R_l) (paper Eq. 15): B l = 10 N/A, R_i = R_l = 0.5 ohm give
     * C_l = 100 N s/m exactly in floating point, so the run must be
     * identical (exact equality). With a coil inductance the transducer is a
     * first-order lag of time constant L/R; as L -> 0 the power tends to the
     * L = 0 value: within 1 % at L/R = 1e-5 s (omega L/R ~ 0.01 at the lever
     * frequency), and the difference shrinks with L. */
    eeh_params p;
    base(&p);
    p.vehicle_kind = EEH_VEH_LOADS;
    p.R_internal = p.R_load = 0.5;
    p.Cl = 100.0;
    eeh_summary a, b, c, d;
    eeh_error err = {0};
    ck_assert_msg(eeh_run(&p, NULL, &a, &err) == EEH_OK, "%s", err.msg);
    p.Cl = 0.0;
    p.Bl = 10.0;
    ck_assert_msg(eeh_run(&p, NULL, &b, &err) == EEH_OK, "%s", err.msg);
    ck_assert_double_eq(a.tip_vel_rms, b.tip_vel_rms);
    ck_assert_double_eq(a.power_mean, b.power_mean);
    ck_assert_double_eq(a.energy, b.energy);
    ck_assert_double_eq(a.stroke, b.stroke);
    ck_assert_double_eq(a.force_max, b.force_max);
    ck_assert_double_eq(a.voltage_oc_peak, b.voltage_oc_peak);
    ck_assert_double_eq(a.voltage_load_peak, b.voltage_load_peak);
    p.inductance = 1e-5;
    ck_assert_msg(eeh_run(&p, NULL, &c, &err) == EEH_OK, "%s", err.msg);
    p.inductance = 1e-4;
    ck_assert_msg(eeh_run(&p, NULL, &d, &err) == EEH_OK, "%s", err.msg);
    double ec = fabs(c.power_mean / a.power_mean - 1), ed = fabs(d.power_mean / a.power_mean - 1);
    printf("inductance: P(L=0) %.6g W, P(1e-5 H) %.6g W (%.3g %%), P(1e-4 H) %.6g W (%.3g %%)\n", a.power_mean,
           c.power_mean, 100 * ec, d.power_mean, 100 * ed);
    ck_assert_double_le(ec, 0.01);
    ck_assert_double_lt(ec, ed);
}
END_TEST

START_TEST(stiff_connection_tends_to_rigid)
{
    /* Reference: the rigid rail-lever connection (lever.k_connection = 0,
     * shared DOF). A connection spring of 1e10 N/m (~70x the rail's point
     * stiffness) must give the same PAF within 0.05 % (measured 0.002 %),
     * and 1e8 N/m must be farther off (measured 0.9 %): the limit is
     * approached from the elastic side. Constant loads: cheaper, same claim. */
    eeh_params p;
    base(&p);
    p.vehicle_kind = EEH_VEH_LOADS;
    eeh_evaluator *ev;
    eeh_error err = {0};
    ck_assert_int_eq(eeh_evaluator_create(&ev, &err), EEH_OK);
    const double ks[3] = {0.0, 1e8, 1e10};
    double paf[3];
    for (int i = 0; i < 3; i++) {
        p.lever_k_conn = ks[i];
        eeh_summary s;
        ck_assert_msg(eeh_evaluate(ev, &p, NULL, &s, &err) == EEH_OK, "%s", err.msg);
        paf[i] = s.paf;
    }
    printf("connection: PAF rigid %.6g, k 1e8 %.6g, k 1e10 %.6g\n", paf[0], paf[1], paf[2]);
    ck_assert_double_le(fabs(paf[2] / paf[0] - 1), 5e-4);
    ck_assert_double_gt(fabs(paf[1] / paf[0] - 1), fabs(paf[2] / paf[0] - 1));
    eeh_evaluator_destroy(ev);
}
END_TEST

typedef struct owcase {
    const char *id;
    double EI, Cl, r;
    double max_diff; /* allowed |PAF_one / PAF_two - 1| */
} owcase;

START_TEST(oneway_vs_twoway)
{
    /* Reference: the two-way run. Measured on the default problem (car, 300
     * km/h, no irregularity), |PAF_one / PAF_two - 1| was: T5 (EI 1e4, C_l
     * 100, r_l 10) 6.9 %; T6 peak (EI 1.29e4) 4.3 %; T2 light damping (EI
     * 1e3, C_l 10, r_l 4) 3.9 %; T8 (EI 1e3, C_l 1e3, r_l 10) 0.19 %; large
     * C_l (3000, r_l 10) 0.03 %. The bounds below are those figures plus a
     * margin (1 point, or 0.5 point for the small ones), so a regression in
     * either path shows. The one-way error estimate must be within a factor
     * 3 of the measured power difference (measured ratio 0.02 - 2.8 over 27
     * paper cases, see oneway.c) and two-way results carry none. */
    const owcase cases[] = {{"T5", 1e4, 100, 10, 0.08},  {"T6", 1.29e4, 100, 10, 0.055}, {"T2", 1e3, 10, 4, 0.05},
                            {"T8", 1e3, 1e3, 10, 0.007}, {"Cl3000", 1e3, 3e3, 10, 0.005}};
    eeh_evaluator *ev;
    eeh_error err = {0};
    ck_assert_int_eq(eeh_evaluator_create(&ev, &err), EEH_OK);
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const owcase *c = &cases[i];
        eeh_params p;
        base(&p);
        p.lever_EI = c->EI;
        p.Cl = c->Cl;
        p.lever_ratio = c->r;
        eeh_summary two, one;
        p.coupling = EEH_COUPLING_TWO_WAY;
        ck_assert_msg(eeh_evaluate(ev, &p, NULL, &two, &err) == EEH_OK, "%s", err.msg);
        p.coupling = EEH_COUPLING_ONE_WAY;
        ck_assert_msg(eeh_evaluate(ev, &p, NULL, &one, &err) == EEH_OK, "%s", err.msg);
        double dpaf = one.paf / two.paf - 1, dP = fabs(one.power_mean / two.power_mean - 1);
        printf("%s: PAF two-way %.5g, one-way %.5g (%+.3g %%), power %+.3g %%, estimate %.3g %%; force increase %.3g %%\n",
               c->id, two.paf, one.paf, 100 * dpaf, 100 * (one.power_mean / two.power_mean - 1),
               100 * one.oneway_error, 100 * two.force_increase);
        ck_assert_double_le(fabs(dpaf), c->max_diff);
        ck_assert_double_le(dP, 3.0 * one.oneway_error);
        ck_assert(isnan(two.oneway_error));
        ck_assert(isnan(one.force_increase));
        ck_assert_double_eq(one.paf_rigid, c->r * c->r);
        ck_assert_double_gt(two.lever_f1, 0);
    }
    eeh_evaluator_destroy(ev);
}
END_TEST

START_TEST(paper_figures_shape)
{
    /* Reference: paper Sec. 5 / Fig. 12 (T8): with the EEH the max
     * wheel-rail force is slightly larger and the rail acceleration barely
     * changes. Pinned as: 0 < force_increase < 2 % and |acc_rms_change| <
     * 5 %. Also the rail-mounted harvester is its own reference (PAF = 1,
     * exact). */
    eeh_params p;
    base(&p);
    p.lever_EI = 1e3;
    p.Cl = 1e3;
    p.lever_ratio = 10;
    eeh_evaluator *ev;
    eeh_error err = {0};
    ck_assert_int_eq(eeh_evaluator_create(&ev, &err), EEH_OK);
    eeh_summary s;
    ck_assert_msg(eeh_evaluate(ev, &p, NULL, &s, &err) == EEH_OK, "%s", err.msg);
    printf("T8: force increase %.3g %%, acc rms change %.3g %%, acc max change %.3g %%\n", 100 * s.force_increase,
           100 * s.acc_rms_change, 100 * s.acc_max_change);
    ck_assert_double_gt(s.force_increase, 0);
    ck_assert_double_lt(s.force_increase, 0.02);
    ck_assert_double_lt(fabs(s.acc_rms_change), 0.05);
    p.mount = EEH_MOUNT_RAIL;
    ck_assert_msg(eeh_evaluate(ev, &p, NULL, &s, &err) == EEH_OK, "%s", err.msg);
    ck_assert_double_eq(s.paf, 1.0);
    ck_assert_double_eq(s.ref_vel_rms, s.tip_vel_rms);
    eeh_evaluator_destroy(ev);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("eeh");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 600);
    tcase_add_test(tc, rigid_limit);
    tcase_add_test(tc, physical_harvester_equals_its_Cl);
    tcase_add_test(tc, stiff_connection_tends_to_rigid);
    tcase_add_test(tc, oneway_vs_twoway);
    tcase_add_test(tc, paper_figures_shape);
    suite_add_tcase(s, tc);
    return eeht_run_suite(s);
}

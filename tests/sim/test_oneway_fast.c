/* test_oneway_fast.c: the fast one-way path (eeh.oneway_method = fast,
 * sim/oneway_fast.c) against Newmark time stepping of the same lever run
 * (eeh.oneway_method = time, solve/newmark.c).
 *
 * Reference: the time-stepped one-way run on the same drive (the drive is
 * shared: eeh.oneway_method is not part of the companion key). Both paths
 * step the same recursion (same M, C, K, dt, beta, gamma, initial state,
 * the same factor of A0), only the order of the arithmetic differs, so
 * every figure agrees to round-off. Tolerance: 1e-9 relative on every
 * figure of eeh_summary_table and on the per-harvester arrays (issue 24;
 * measured on this machine <= 2e-12 over these designs, printed per
 * design), the step counts equal. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "eeh/evaluate.h"
#include "eeh/problem.h"
#include "eeh/sim.h"
#include "sim/companion.h"
#include "testutil.h"

#define TOL 1e-9

static double rel(double a, double b)
{
    if (isnan(a) && isnan(b)) return 0.0;
    if (a == b) return 0.0;
    double s = fmax(fabs(a), fabs(b));
    return s > 0 ? fabs(a - b) / s : INFINITY;
}

/* one figure: assert and keep the worst */
static void check_fig(const char *what, const char *name, double a, double b, double *worst, const char **wn)
{
    double r = rel(a, b);
    ck_assert_msg(r <= TOL, "%s: %s time %.17g fast %.17g (rel %.3g > %g)", what, name, a, b, r, TOL);
    if (r > *worst) {
        *worst = r;
        *wn = name;
    }
}

/* evaluate p one-way by both methods on ev and compare every figure */
static void compare(eeh_evaluator *ev, const eeh_params *p0, const char *what)
{
    eeh_params p = *p0;
    p.coupling = EEH_COUPLING_ONE_WAY;
    eeh_summary st, sf;
    eeh_error err = {0};
    p.oneway_method = EEH_OW_TIME;
    ck_assert_msg(eeh_evaluate(ev, &p, NULL, &st, &err) == EEH_OK, "%s: %s", what, err.msg);
    p.oneway_method = EEH_OW_FAST;
    ck_assert_msg(eeh_evaluate(ev, &p, NULL, &sf, &err) == EEH_OK, "%s: %s", what, err.msg);
    size_t n;
    const eeh_summary_info *t = eeh_summary_table(&n);
    double worst = 0;
    const char *wn = "-";
    for (size_t i = 0; i < n; i++) {
        if (!strcmp(t[i].name, "wall_time")) continue;
        double a = *(const double *)((const char *)&st + t[i].offset);
        double b = *(const double *)((const char *)&sf + t[i].offset);
        check_fig(what, t[i].name, a, b, &worst, &wn);
    }
    ck_assert_int_eq(st.n_eeh, sf.n_eeh);
    for (int k = 0; k < st.n_eeh; k++) {
        check_fig(what, "eeh_power_mean", st.eeh_power_mean[k], sf.eeh_power_mean[k], &worst, &wn);
        check_fig(what, "eeh_energy", st.eeh_energy[k], sf.eeh_energy[k], &worst, &wn);
        check_fig(what, "eeh_paf", st.eeh_paf[k], sf.eeh_paf[k], &worst, &wn);
        check_fig(what, "eeh_stroke", st.eeh_stroke[k], sf.eeh_stroke[k], &worst, &wn);
        check_fig(what, "eeh_tip_vel_rms", st.eeh_tip_vel_rms[k], sf.eeh_tip_vel_rms[k], &worst, &wn);
        check_fig(what, "eeh_ref_vel_rms", st.eeh_ref_vel_rms[k], sf.eeh_ref_vel_rms[k], &worst, &wn);
    }
    ck_assert(st.steps > 100 && st.steps == sf.steps);
    printf("%-40s PAF %-10.6g stroke %-10.4g stress %-10.4g worst %s %.2e\n", what, st.paf, st.stroke, st.stress_max,
           wn, worst);
}

START_TEST(paper_problems)
{
    /* the one-way problems of the paper's figures at their own parameters
     * (the starting design of each; the study sections are not run) */
    static const char *const files[] = {"fig9a_ratio_opt_cl100", "fig9b_power_cl", "fig10a_ratio_ei100",
                                        "fig10a_ratio_ei_scan", "fig10b_ei_peak"};
    eeh_evaluator *ev;
    eeh_error err = {0};
    ck_assert_int_eq(eeh_evaluator_create(&ev, &err), EEH_OK);
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
        char path[512];
        snprintf(path, sizeof path, "%s/problems/paper/%s.ini", EEH_SOURCE_DIR, files[i]);
        eeh_problem pb;
        eeh_problem_create(&pb);
        ck_assert_msg(eeh_problem_read(&pb, path, &err) == EEH_OK, "%s", err.msg);
        ck_assert_int_eq(pb.params.coupling, EEH_COUPLING_ONE_WAY);
        compare(ev, &pb.params, files[i]);
        eeh_problem_destroy(&pb);
    }
    eeh_evaluator_destroy(ev);
}
END_TEST

START_TEST(random_designs)
{
    /* designs drawn over the paper's study ranges (r_l 2..10, EI 1e2..1e5
     * N m^2, C_l 10..1000 N s/m, log-uniform for EI and C_l) by a fixed
     * linear congruential sequence, on the default drive (German low
     * irregularity) */
    eeh_evaluator *ev;
    eeh_error err = {0};
    ck_assert_int_eq(eeh_evaluator_create(&ev, &err), EEH_OK);
    unsigned long x = 12345;
    for (int i = 0; i < 10; i++) {
        double u[3];
        for (int k = 0; k < 3; k++) {
            x = (x * 6364136223846793005ul + 1442695040888963407ul) & 0xfffffffffffful;
            u[k] = (double)(x >> 8) / (double)(1ul << 40);
        }
        eeh_params p;
        eeh_params_default(&p);
        p.lever_ratio = 2 + 8 * u[0];
        p.lever_EI = pow(10.0, 2 + 3 * u[1]);
        p.Cl = pow(10.0, 1 + 2 * u[2]);
        char what[96];
        snprintf(what, sizeof what, "r_l %.3g EI %.3g C_l %.3g", p.lever_ratio, p.lever_EI, p.Cl);
        compare(ev, &p, what);
    }
    eeh_evaluator_destroy(ev);
}
END_TEST

START_TEST(lever_variants)
{
    /* every part of the lever model the fast path steps: a tip mass on a
     * suspension spring, a compliant rail-lever connection (own near-end
     * DOF), the physical harvester with its coil current a state (B l, L:
     * the quasi-definite charge row), the section form with the stress and
     * fatigue figures (lever.E; the moment from every element), an array
     * of three harvesters (each on its own drive), a lightly damped lever,
     * more elements (a wider profile) */
    eeh_evaluator *ev;
    eeh_error err = {0};
    ck_assert_int_eq(eeh_evaluator_create(&ev, &err), EEH_OK);
    eeh_params p;
    eeh_params_default(&p);
    SET(&p, "lever.tip_mass", "0.2");
    SET(&p, "harvester.k", "2e4");
    compare(ev, &p, "tip mass 0.2 kg, harvester.k 2e4");
    eeh_params_default(&p);
    SET(&p, "lever.k_connection", "5e6");
    compare(ev, &p, "lever.k_connection 5e6");
    eeh_params_default(&p);
    SET(&p, "harvester.Bl", "10");
    SET(&p, "harvester.L", "0.01");
    compare(ev, &p, "harvester.Bl 10, L 0.01");
    eeh_params_default(&p);
    SET(&p, "harvester.Bl", "10");
    compare(ev, &p, "harvester.Bl 10, L 0");
    eeh_params_default(&p);
    SET(&p, "lever.E", "2.1e11");
    SET(&p, "lever.material", "steel");
    compare(ev, &p, "section form, steel fatigue");
    eeh_params_default(&p);
    SET(&p, "eeh.count", "3");
    SET(&p, "eeh.pitch", "0.6");
    compare(ev, &p, "array of 3");
    eeh_params_default(&p);
    SET(&p, "lever.loss_factor", "0.001");
    SET(&p, "harvester.Cl", "1");
    compare(ev, &p, "loss 0.001, C_l 1");
    eeh_params_default(&p);
    SET(&p, "lever.elements", "40");
    compare(ev, &p, "40 elements");
    eeh_evaluator_destroy(ev);
}
END_TEST

START_TEST(method_choice)
{
    /* auto takes the fast path where it applies and time stepping where it
     * does not (the end stops, the diode bridge: their result is then the
     * time path's, bit for bit); fast where it does not apply is bad input
     * naming the key and the reason */
    eeh_evaluator *ev;
    eeh_error err = {0};
    ck_assert_int_eq(eeh_evaluator_create(&ev, &err), EEH_OK);
    eeh_params p;
    eeh_params_default(&p);
    /* the default is time stepping (the committed results' path) */
    ck_assert_int_eq(p.oneway_method, EEH_OW_TIME);
    p.oneway_method = EEH_OW_AUTO;
    p.coupling = EEH_COUPLING_ONE_WAY;
    eeh_summary sa, sb;
    ck_assert_msg(eeh_evaluate(ev, &p, NULL, &sa, &err) == EEH_OK, "%s", err.msg);
    p.oneway_method = EEH_OW_FAST;
    ck_assert_msg(eeh_evaluate(ev, &p, NULL, &sb, &err) == EEH_OK, "%s", err.msg);
    ck_assert_double_eq(sa.paf, sb.paf); /* auto ran the fast path */
    ck_assert_double_eq(sa.stroke, sb.stroke);

    static const char *const nonlinear[][3] = {
        {"harvester.stroke_limit", "0.004", "end stops"},
        {"harvester.circuit", "bridge", "diode bridge"},
    };
    for (size_t i = 0; i < 2; i++) {
        eeh_params_default(&p);
        p.coupling = EEH_COUPLING_ONE_WAY;
        SET(&p, "harvester.Bl", "10");
        SET(&p, "harvester.L", "0.01");
        SET(&p, nonlinear[i][0], nonlinear[i][1]);
        const char *why = NULL;
        ck_assert(!eeh_oneway_fast_applies(&p, &why));
        ck_assert_ptr_nonnull(why);
        ck_assert_msg(strstr(why, nonlinear[i][2]), "%s", why);
        SET(&p, "eeh.oneway_method", "fast");
        ck_assert_int_eq(eeh_evaluate(ev, &p, NULL, &sa, &err), EEH_E_INPUT);
        ck_assert_msg(strstr(err.msg, "eeh.oneway_method") && strstr(err.msg, nonlinear[i][2]), "%s", err.msg);
        SET(&p, "eeh.oneway_method", "auto");
        ck_assert_msg(eeh_evaluate(ev, &p, NULL, &sa, &err) == EEH_OK, "%s", err.msg);
        SET(&p, "eeh.oneway_method", "time");
        ck_assert_msg(eeh_evaluate(ev, &p, NULL, &sb, &err) == EEH_OK, "%s", err.msg);
        eeht_same_summary(&sa, &sb, nonlinear[i][2]); /* auto fell back to time stepping */
    }
    eeh_params_default(&p);
    SET(&p, "solver.beta", "0.2");
    ck_assert(!eeh_oneway_fast_applies(&p, NULL));
    eeh_evaluator_destroy(ev);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("oneway_fast");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 600);
    tcase_add_test(tc, method_choice);
    tcase_add_test(tc, paper_problems);
    tcase_add_test(tc, random_designs);
    tcase_add_test(tc, lever_variants);
    suite_add_tcase(s, tc);
    return eeht_run_suite(s);
}

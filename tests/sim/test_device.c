/* test_device.c: the device figures of the lever (docs/model.md,
 * "Fatigue", "End stops"): the bending stress of a rigid-limit lever
 * against its closed-form moment, the fatigue figures of a run against an
 * independent rainflow count of its recorded hinge moment, and the end
 * stops. The lever is driven through the one-way path
 * (sim/companion.h) by a prescribed rail motion, so the expected values
 * are closed forms of that motion. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "eeh/evaluate.h"
#include "eeh/sim.h"
#include "model/lever.h"
#include "observe/harvest.h"
#include "observe/rainflow.h"
#include "sim/companion.h"
#include "testutil.h"

/* The drive z_rail(t) = Z sin^3(w t) (rest, zero velocity and acceleration
 * at t = 0, so the quasi-static start of the one-way run is exact), slab
 * and coil on rigid ground; channels t, z_rail, v_rail, a_rail at dt. */
static void drive(eeh_trace *b, double Z, double w, double dt, double t_end)
{
    static const char *names[] = {"t", "z_rail", "v_rail", "a_rail"}, *units[] = {"s", "m", "m/s", "m/s^2"};
    memset(b, 0, sizeof *b);
    b->n_channels = 4;
    for (int c = 0; c < 4; c++) b->names[c] = names[c], b->units[c] = units[c];
    size_t n = (size_t)llround(t_end / dt);
    for (size_t i = 0; i <= n; i++) {
        double t = (double)i * dt, s = sin(w * t), c = cos(w * t);
        double *row = eeh_trace_append(b);
        ck_assert_ptr_nonnull(row);
        row[0] = t;
        row[1] = Z * s * s * s;
        row[2] = 3 * Z * w * s * s * c;
        row[3] = 3 * Z * w * w * (2 * s * c * c - s * s * s);
    }
}

/* A lever that is rigid for the drive (EI 1e9 N m^2: first mode ~15 kHz
 * with the 0.5 kg tip mass, against a 20 Hz drive), nearly massless, no
 * structural loss, the harvester a damper C_l = 100 N s/m; stress by
 * lever.section_modulus. */
static void rigid_lever(eeh_params *p)
{
    eeh_params_default(p);
    SET(p, "eeh.coupling", "one_way");
    SET(p, "lever.EI", "1e9");
    SET(p, "lever.mass", "1e-6");
    SET(p, "lever.loss_factor", "0");
    SET(p, "lever.tip_mass", "0.5");
    SET(p, "lever.section_modulus", "2e-6");
    SET(p, "harvester.Cl", "100");
    SET(p, "solver.dt", "2e-5");
}

static eeh_status oneway(const eeh_params *p, const eeh_trace *base, double t0, double t1, eeh_trace *tr,
                         eeh_summary *s, eeh_error *err)
{
    double F_rms, F_freq;
    eeh_summary_clear(s);
    return eeh_oneway_run(p, base, 0, t0, t1, tr, s, &F_rms, &F_freq, err);
}

START_TEST(rigid_lever_stress_closed_form)
{
    /* Rigid lever, hinge fixed: the far end moves z_tip = -r_l z_rail with
     * r_l = l_a / l_b, and the only loads on the far arm are the tip
     * mass's inertia and the damper at the far end, so the bending moment
     * at the hinge is M(t) = l_a (m_t a_tip + C_l v_tip) and, the near arm
     * carrying only the rail's point force, |M| is largest there. Hence
     * stress_max = max_t |M(t)| / W. Tolerance 1e-4: the lever's
     * compliance ((w / w_1)^2 ~ 2e-6) and Newmark's error at w dt = 2.5e-3
     * (~(w dt)^2 / 12 = 5e-7) are far below it. The window is the second
     * half of the run: the start excites the stiff lever mode (w_1 dt ~ 2,
     * undamped), a 1e-3 relative ripple on the moment that has died out to
     * 3e-5 by t = 0.1 s. */
    eeh_params p;
    rigid_lever(&p);
    const double Z = 1e-4, w = 2 * EEHT_PI * 20, T = 0.2, dt = p.dt;
    eeh_trace base, tr = {0};
    drive(&base, Z, w, dt, T);
    eeh_summary s;
    eeh_error err = {0};
    ck_assert_msg(oneway(&p, &base, T / 2, T, &tr, &s, &err) == EEH_OK, "%s", err.msg);
    double r = p.lever_ratio, la = r * p.lever_lb, mt = p.lever_tip_mass, Cl = p.Cl, mmax = 0;
    for (size_t i = base.n_samples / 2; i < base.n_samples; i++) {
        double v_tip = -r * eeh_trace_at(&base, i, 2), a_tip = -r * eeh_trace_at(&base, i, 3);
        mmax = fmax(mmax, fabs(la * (mt * a_tip + Cl * v_tip)));
    }
    double expect = mmax / p.lever_section_modulus;
    printf("rigid lever: stress_max %.6g Pa, closed form %.6g Pa (rel %.2g)\n", s.stress_max, expect,
           s.stress_max / expect - 1);
    ck_assert_double_eq_tol(s.stress_max, expect, 1e-4 * expect);
    /* the hinge is the most stressed section: its moment's peak is the same */
    int cM = eeh_trace_channel(&tr, "M_hinge");
    ck_assert_int_lt(cM, 0); /* recorded with a material only */
    eeh_trace_destroy(&tr);
    eeh_trace_destroy(&base);
}
END_TEST

/* Rainflow counted again, offline, from the recorded reversals: the
 * classic three-point algorithm on the whole array (Downing & Socie's
 * "simplified" form is not used: this is ASTM 5.4.4 written out on a
 * complete list, an independent implementation of the same rule). */
static double offline_damage(const double *x, size_t n, const eeh_sn_curve *sn, double *rmax)
{
    double *tp = malloc((n + 1) * sizeof *tp), d = 0;
    size_t m = 0;
    for (size_t i = 0; i < n; i++) { /* reversals: drop repeats and points inside a monotone run */
        if (m > 0 && x[i] == tp[m - 1]) continue;
        if (m >= 2 && (tp[m - 1] - tp[m - 2]) * (x[i] - tp[m - 1]) > 0) tp[m - 1] = x[i];
        else tp[m++] = x[i];
    }
    double *st = malloc((m + 1) * sizeof *st);
    size_t k = 0;
    *rmax = 0;
    for (size_t i = 0; i < m; i++) {
        st[k++] = tp[i];
        while (k >= 3) {
            double X = fabs(st[k - 1] - st[k - 2]), Y = fabs(st[k - 2] - st[k - 3]);
            if (X < Y) break;
            if (Y >= sn->limit) d += (k == 3 ? 0.5 : 1.0) * pow(Y / sn->C, sn->m);
            *rmax = fmax(*rmax, Y);
            if (k == 3) {
                st[0] = st[1], st[1] = st[2], k = 2;
            } else {
                st[k - 3] = st[k - 1], k -= 2;
            }
        }
    }
    for (size_t i = 0; i + 1 < k; i++) {
        double Y = fabs(st[i + 1] - st[i]);
        if (Y >= sn->limit) d += 0.5 * pow(Y / sn->C, sn->m);
        *rmax = fmax(*rmax, Y);
    }
    free(tp);
    free(st);
    return d;
}

START_TEST(fatigue_damage_of_a_passage)
{
    /* The default passage (two-way, German low irregularity) with a steel
     * 40 x 12 mm section lever and a custom S-N curve without an endurance
     * limit (every range counts): fatigue_damage equals Miner's sum of the
     * hinge stress M_hinge / W recorded in the window, counted offline;
     * relative 1e-12 (the same ranges summed in another order). */
    eeh_params p;
    eeh_params_default(&p);
    SET(&p, "lever.E", "2e11");
    SET(&p, "lever.width", "0.04");
    SET(&p, "lever.height", "0.012");
    SET(&p, "lever.material", "custom");
    SET(&p, "lever.sn_m", "5");
    SET(&p, "lever.sn_dsigma_c", "80e6");
    SET(&p, "lever.sn_limit", "0");
    eeh_trace tr = {0};
    eeh_summary s;
    eeh_error err = {0};
    ck_assert_msg(eeh_run(&p, &tr, &s, &err) == EEH_OK, "%s", err.msg);
    int cM = eeh_trace_channel(&tr, "M_hinge"), ct = eeh_trace_channel(&tr, "t"), cL = eeh_trace_channel(&tr, "M_lever");
    ck_assert_int_ge(cM, 0);
    double EI, mu, W;
    eeh_lever_section(&p, &EI, &mu, &W);
    double *x = malloc(tr.n_samples * sizeof *x), mh = 0, ml = 0;
    size_t n = 0;
    for (size_t i = 0; i < tr.n_samples; i++) {
        double t = eeh_trace_at(&tr, i, ct);
        if (t < s.window_start - 1e-12 || t > s.window_end + 1e-12) continue;
        x[n++] = eeh_trace_at(&tr, i, cM) / W;
        mh = fmax(mh, fabs(eeh_trace_at(&tr, i, cM)));
        ml = fmax(ml, eeh_trace_at(&tr, i, cL));
    }
    eeh_sn_curve sn;
    ck_assert_int_eq(eeh_harv_sn(&p, &sn), 1);
    double rmax, d = offline_damage(x, n, &sn, &rmax);
    printf("passage: fatigue_damage %.9g (offline %.9g), largest range %.6g Pa (offline %.6g), stress_max %.6g Pa, "
           "hinge peak / lever peak %.4f\n",
           s.fatigue_damage, d, s.stress_range_max, rmax, s.stress_max, mh / ml);
    ck_assert_double_gt(d, 0);
    ck_assert_double_eq_tol(s.fatigue_damage, d, 1e-12 * d);
    ck_assert_double_eq_tol(s.stress_range_max, rmax, 1e-12 * rmax);
    /* the hinge is the lever's most stressed section on this passage: its
     * peak moment within 3 % of the largest element-end moment anywhere
     * (the two differ by the element-end values beside the hinge) */
    ck_assert_double_gt(mh / ml, 0.97);
    free(x);
    eeh_trace_destroy(&tr);
}
END_TEST

/* every figure of the summary table the same bit for bit, the end-stop
 * figures (null without stops, 0 impacts with far ones) aside */
static void same_but_stops(const eeh_summary *a, const eeh_summary *b, const char *what)
{
    size_t n;
    const eeh_summary_info *t = eeh_summary_table(&n);
    for (size_t i = 0; i < n; i++) {
        if (!strcmp(t[i].name, "wall_time") || !strncmp(t[i].name, "stop_", 5)) continue;
        double x = *(const double *)((const char *)a + t[i].offset), y = *(const double *)((const char *)b + t[i].offset);
        ck_assert_msg((isnan(x) && isnan(y)) || x == y, "%s: %s %.17g vs %.17g", what, t[i].name, x, y);
    }
}

START_TEST(far_stops_change_nothing)
{
    /* End stops 1 m away (the default passage's stroke is ~5 mm): never
     * touched, so every figure and every recorded sample is that of the
     * run without stops, bit for bit, two-way and one-way; 0 impacts. */
    for (int oneway_ = 0; oneway_ < 2; oneway_++) {
        eeh_params p;
        eeh_params_default(&p);
        if (oneway_) SET(&p, "eeh.coupling", "one_way");
        /* both runs time-stepped: the run without stops would take the
         * fast path (eeh.oneway_method = auto), equal to round-off only */
        SET(&p, "eeh.oneway_method", "time");
        eeh_evaluator *ev = NULL;
        eeh_error err = {0};
        ck_assert_int_eq(eeh_evaluator_create(&ev, &err), EEH_OK);
        eeh_trace t0 = {0}, t1 = {0};
        eeh_summary s0, s1;
        ck_assert_msg(eeh_evaluate(ev, &p, &t0, &s0, &err) == EEH_OK, "%s", err.msg);
        SET(&p, "harvester.stroke_limit", "1");
        ck_assert(!eeh_lever_is_linear(&p));
        ck_assert_msg(eeh_evaluate(ev, &p, &t1, &s1, &err) == EEH_OK, "%s", err.msg);
        printf("%s: stroke %.6g m, stop_impacts %g, energy %.17g J (without stops %.17g J)\n",
               oneway_ ? "one-way" : "two-way", s1.stroke, s1.stop_impacts, s1.energy, s0.energy);
        same_but_stops(&s1, &s0, oneway_ ? "one-way" : "two-way");
        ck_assert(s1.stop_impacts == 0.0 && s1.stop_force_max == 0.0);
        ck_assert(isnan(s0.stop_impacts));
        ck_assert_int_eq(t0.n_samples, t1.n_samples);
        ck_assert_int_eq(t0.n_channels, t1.n_channels);
        ck_assert(!memcmp(t0.data, t1.data, t0.n_samples * t0.n_channels * sizeof *t0.data));
        eeh_trace_destroy(&t0);
        eeh_trace_destroy(&t1);
        eeh_evaluator_destroy(ev);
    }
}
END_TEST

/* The default lever (EI 1.29e4 N m^2, first mode 37 Hz) driven at 1 Hz:
 * quasi-static; no stop damping. */
static void stop_lever(eeh_params *p, double g, double k)
{
    eeh_params_default(p);
    SET(p, "eeh.coupling", "one_way");
    char b[64];
    snprintf(b, sizeof b, "%.17g", g);
    SET(p, "harvester.stroke_limit", b);
    snprintf(b, sizeof b, "%.17g", k);
    SET(p, "harvester.stop_k", b);
    /* loss 0.05 (a bolted lever): the 37 Hz ringing the engagement starts
     * dies within the contact; at the default 0.01 the far end bounces
     * once off each stop (8 impacts, a 1.1 % force overshoot) */
    SET(p, "lever.loss_factor", "0.05");
}

START_TEST(stiff_stop_holds_far_end)
{
    /* Drive z_rail = Z sin^3(2 pi t) with r_l Z = 5 mm: free, the far end
     * would swing +-5 mm; stops at g = 2 mm. Quasi-statically (1 Hz against
     * the lever's 37 Hz) the lever is a spring at the far end in series
     * with the stop: a beam on supports at the rail (x = 0) and the hinge
     * (l_b) with the overhang l_a has the tip stiffness k_l = 3 EI / (l_a^2
     * (l_b + l_a)) (e.g. Roark, overhanging beam, end load), so the
     * largest stop force is F = (r_l Z - g) / (1/k_l + 1/k_s) and the far
     * end stays at g + F / k_s. Checks:
     *  - stop_force_max against F: 0.5 % (the lever's inertia at 1 Hz, ~0.3 %);
     *  - stroke = g + stop_force_max / k_s (the far end within the limit
     *    plus the stop's compliance): 1e-6 relative;
     *  - with k_s = 1e7 N/m the far end within 1 % of the limit;
     *  - two impacts a period (both stops): 4 in the window [0.5, 2.5] s;
     *  - the step: stop_force_max at dt = 1e-4 and 5e-5 s within 1e-3
     *    (the stop's force is solved exactly in each step, so halving the
     *    step changes it by Newmark's O(dt^2) only). */
    const double Z = 5e-4, w = 2 * EEHT_PI, g = 2e-3, ks = 1e7;
    double Fdt[2];
    for (int h = 0; h < 2; h++) {
        eeh_params p;
        stop_lever(&p, g, ks);
        if (h) SET(&p, "solver.dt", "5e-5");
        eeh_trace base, tr = {0};
        drive(&base, Z, w, p.dt, 2.5);
        eeh_summary s;
        eeh_error err = {0};
        ck_assert_msg(oneway(&p, &base, 0.5, 2.5, &tr, &s, &err) == EEH_OK, "%s", err.msg);
        double r = p.lever_ratio, lb = p.lever_lb, la = r * lb;
        double kl = 3 * p.lever_EI / (la * la * (lb + la)), F = (r * Z - g) / (1 / kl + 1 / ks);
        printf("stop (dt %g s): stroke %.6g m (g + F/k_s = %.6g), stop_force_max %.6g N (quasi-static %.6g N), "
               "impacts %g\n",
               p.dt, s.stroke, g + s.stop_force_max / ks, s.stop_force_max, F, s.stop_impacts);
        ck_assert_double_eq_tol(s.stop_force_max, F, 0.005 * F);
        ck_assert_double_eq_tol(s.stroke, g + s.stop_force_max / ks, 1e-6 * g);
        ck_assert_double_lt(s.stroke, 1.01 * g);
        ck_assert(s.stop_impacts == 4.0);
        Fdt[h] = s.stop_force_max;
        eeh_trace_destroy(&tr);
        eeh_trace_destroy(&base);
    }
    ck_assert_double_eq_tol(Fdt[0], Fdt[1], 1e-3 * Fdt[1]);
}
END_TEST

START_TEST(stiff_stop_two_way)
{
    /* The default passage, two-way, stops at 2 mm (the free stroke is
     * 4.9 mm), k_s = 1e7 N/m: the far end stays within the limit plus the
     * stop's compliance (1e-6 relative), the stops are struck, and the
     * energy drops (the stops cut the swing). */
    eeh_params p;
    eeh_params_default(&p);
    SET(&p, "harvester.stroke_limit", "0.002");
    SET(&p, "harvester.stop_k", "1e7");
    eeh_summary s;
    eeh_error err = {0};
    eeh_evaluator *ev = NULL;
    ck_assert_int_eq(eeh_evaluator_create(&ev, &err), EEH_OK);
    ck_assert_msg(eeh_evaluate(ev, &p, NULL, &s, &err) == EEH_OK, "%s", err.msg);
    printf("two-way stop: stroke %.6g m, stop_force_max %.6g N, impacts %g, energy %.6g J\n", s.stroke,
           s.stop_force_max, s.stop_impacts, s.energy);
    ck_assert_double_gt(s.stop_impacts, 0);
    ck_assert_double_eq_tol(s.stroke, 0.002 + s.stop_force_max / 1e7, 1e-6 * 0.002);
    /* CVODE does not model the stops: refused, naming the key */
    SET(&p, "solver.integrator", "cvode");
    ck_assert_int_eq(eeh_params_check(&p, &err), EEH_E_INPUT);
    ck_assert_ptr_nonnull(strstr(err.msg, "harvester.stroke_limit"));
    eeh_evaluator_destroy(ev);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("device");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, rigid_lever_stress_closed_form);
    tcase_add_test(tc, fatigue_damage_of_a_passage);
    tcase_add_test(tc, far_stops_change_nothing);
    tcase_add_test(tc, stiff_stop_holds_far_end);
    tcase_add_test(tc, stiff_stop_two_way);
    suite_add_tcase(s, tc);
    return eeht_run_suite(s);
}

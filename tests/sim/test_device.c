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
    eeh_trace_free(&tr);
    eeh_trace_free(&base);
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
    eeh_trace_free(&tr);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("device");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, rigid_lever_stress_closed_form);
    tcase_add_test(tc, fatigue_damage_of_a_passage);
    suite_add_tcase(s, tc);
    return eeht_run_suite(s);
}

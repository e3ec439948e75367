/* test_rectifier.c: the diode bridge into storage (harvester.circuit =
 * bridge; docs/model.md, "Rectifier") against closed forms: a sinusoidal
 * EMF into a battery (conduction angle, mean charging current), the
 * ideal-diode limit against the resistive circuit, and the step and the
 * coil's time constant converging. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "eeh/evaluate.h"
#include "eeh/sim.h"
#include "model/lever.h"
#include "sim/companion.h"
#include "testutil.h"

/* z_rail = Z sin(w t), slab on rigid ground, at dt over [0, t_end] */
static void drive_sin(eeh_trace *b, double Z, double w, double dt, double t_end)
{
    static const char *names[] = {"t", "z_rail", "v_rail", "a_rail"}, *units[] = {"s", "m", "m/s", "m/s^2"};
    memset(b, 0, sizeof *b);
    b->n_channels = 4;
    for (int c = 0; c < 4; c++) b->names[c] = names[c], b->units[c] = units[c];
    size_t n = (size_t)llround(t_end / dt);
    for (size_t i = 0; i <= n; i++) {
        double t = (double)i * dt, *row = eeh_trace_append(b);
        ck_assert_ptr_nonnull(row);
        row[0] = t;
        row[1] = Z * sin(w * t);
        row[2] = Z * w * cos(w * t);
        row[3] = -Z * w * w * sin(w * t);
    }
}

#define SETF(p, key, v)                                                                                            \
    do {                                                                                                           \
        char b_[64];                                                                                               \
        snprintf(b_, sizeof b_, "%.17g", (double)(v));                                                             \
        SET(p, key, b_);                                                                                           \
    } while (0)

typedef struct battery_run {
    double mean_i, frac; /* A, mean |I| (energy_stored / (V_b T)); conduction fraction of the samples */
} battery_run;

/* A rigid lever (EI 1e9 N m^2, ~massless, 0.5 kg tip) one-way: the far end
 * moves v_tip = -r_l v_rail whatever the coil does, so the EMF is exactly
 * E cos(w t), E = B l r_l Z w. Numerical damping (gamma 0.6) quiets the
 * stiff lever mode the start excites. */
static battery_run battery_sh(double tau, double dt, double E, double w, double Vb, double Vf, double R_i, double R_b,
                              double Is, double n_id, double *i_rms)
{
    eeh_params p;
    eeh_params_default(&p);
    SET(&p, "eeh.coupling", "one_way");
    SET(&p, "lever.EI", "1e9");
    SET(&p, "lever.mass", "1e-6");
    SET(&p, "lever.loss_factor", "0");
    SET(&p, "lever.tip_mass", "0.5");
    SET(&p, "solver.gamma", "0.6");
    SET(&p, "solver.beta", "0.3025");
    SETF(&p, "solver.dt", dt);
    SET(&p, "harvester.Bl", "10");
    SETF(&p, "harvester.R_internal", R_i);
    SETF(&p, "harvester.L", tau * (R_i + R_b));
    SET(&p, "harvester.circuit", "bridge");
    SET(&p, "harvester.storage", "battery");
    SETF(&p, "harvester.store_V", Vb);
    SETF(&p, "harvester.store_R", R_b);
    SETF(&p, "harvester.diode_vf", Vf);
    SETF(&p, "harvester.diode_is", Is);
    SETF(&p, "harvester.diode_n", n_id);
    double Z = E / (10 * p.lever_ratio * w), T0 = 0.1, T1 = 0.2;
    eeh_trace base, tr = {0};
    drive_sin(&base, Z, w, dt, T1);
    eeh_summary s;
    eeh_summary_clear(&s);
    eeh_error err = {0};
    double F_rms, F_freq;
    ck_assert_msg(eeh_oneway_run(&p, &base, 0, T0, T1, &tr, &s, &F_rms, &F_freq, &err) == EEH_OK, "%s", err.msg);
    int ct = eeh_trace_channel(&tr, "t"), cI = eeh_trace_channel(&tr, "I_coil");
    size_t n = 0, on = 0;
    double i2 = 0;
    for (size_t i = 0; i < tr.n_samples; i++) {
        double t = eeh_trace_at(&tr, i, ct);
        if (t < T0 - 1e-12 || t > T1 + 1e-12) continue;
        n++;
        on += fabs(eeh_trace_at(&tr, i, cI)) > 1e-9;
        i2 += eeh_trace_at(&tr, i, cI) * eeh_trace_at(&tr, i, cI);
    }
    if (i_rms) *i_rms = sqrt(i2 / (double)n);
    ck_assert(s.store_v_end == Vb);
    eeh_trace_destroy(&tr);
    eeh_trace_destroy(&base);
    return (battery_run){s.energy_stored / (Vb * (T1 - T0)), (double)on / (double)n};
}

static battery_run battery(double tau, double dt, double E, double w, double Vb, double Vf, double R_i, double R_b)
{
    return battery_sh(tau, dt, E, w, Vb, Vf, R_i, R_b, 0.0, 1.0, NULL);
}

/* The coil with Shockley diodes into the battery, by itself: L I' = e(t) -
 * R I - sign(I) (V_b + 2 n V_T ln(1 + |I| / I_s)) while it conducts; at I
 * = 0 it stays blocked while |e| <= V_b. Backward Euler at step h (the
 * diode's small-current resistance 2 n V_T / I_s makes the equation stiff:
 * an explicit method would need h < 1e-9 s), each step's current by
 * bisection on the monotone residual, an independent code from the
 * library's. Returns the mean |I| and the rms of I over [T0, T1]. */
static void shockley_ref(double E, double w, double Vb, double R, double L, double Is, double n_id, double h, double T0,
                         double T1, double *mean_i, double *rms_i)
{
    const double nvt = n_id * 0.025852;
    double I = 0, s1 = 0, s2 = 0;
    size_t cnt = 0, steps = (size_t)llround(T1 / h);
    for (size_t k = 1; k <= steps; k++) {
        double t = (double)k * h, e = E * cos(w * t);
        /* x = |I_{n+1}| with sign sg: L (sg x - I) / h = e - R sg x - sg (V_b + 2 nvt ln(1 + x / I_s)) */
        double drive = L * I / h + e; /* the voltage that would drive the current with the bridge shorted */
        if (fabs(drive) <= Vb) {
            I = 0.0;
        } else {
            double sg = drive > 0 ? 1 : -1, a = fabs(drive), lo = 0, hi = a / (L / h + R);
            for (int it = 0; it < 100; it++) {
                double x = 0.5 * (lo + hi), g = (L / h + R) * x + Vb + 2 * nvt * log1p(x / Is) - a;
                if (g > 0) hi = x;
                else lo = x;
            }
            I = sg * 0.5 * (lo + hi);
        }
        if (t >= T0 - 1e-12) {
            s1 += fabs(I);
            s2 += I * I;
            cnt++;
        }
    }
    *mean_i = s1 / (double)cnt;
    *rms_i = sqrt(s2 / (double)cnt);
}

START_TEST(shockley_against_rk4)
{
    /* Shockley diodes (I_s = 1e-6 A, n = 1.5) into V_b = 0.5 V, R = 1.1 ohm,
     * tau = L / R = 1e-4 s, E = 1.257 V at 20 Hz: the bridge run (implicit
     * Newton for the diode law in each step, dt = 5e-6 s) against the
     * coil's ODE integrated alone by backward Euler at h = 1e-7 s: mean
     * charging current and rms current within 1e-3. */
    const double w = 2 * EEHT_PI * 20, E = 10 * 10 * 1e-4 * w, Vb = 0.5, Ri = 1.0, Rb = 0.1, tau = 1e-4;
    double rms, mean_rk, rms_rk;
    battery_run b = battery_sh(tau, 5e-6, E, w, Vb, 0.0, Ri, Rb, 1e-6, 1.5, &rms);
    shockley_ref(E, w, Vb, Ri + Rb, tau * (Ri + Rb), 1e-6, 1.5, 1e-7, 0.1, 0.2, &mean_rk, &rms_rk);
    printf("Shockley bridge: mean current %.6g A (backward Euler %.6g, rel %+.2e), rms %.6g A (%.6g)\n", b.mean_i, mean_rk,
           b.mean_i / mean_rk - 1, rms, rms_rk);
    ck_assert_double_eq_tol(b.mean_i, mean_rk, 1e-3 * mean_rk);
    ck_assert_double_eq_tol(rms, rms_rk, 1e-3 * rms_rk);
}
END_TEST

START_TEST(battery_conduction_closed_form)
{
    /* Full-wave bridge, constant forward drop V_f per diode, into a battery
     * V_b with internal resistance R_b, driven by e = E cos(w t): with the
     * coil's L -> 0 the current is (|e| - V_T) / R (V_T = V_b + 2 V_f, R =
     * R_i + R_b) while |e| > V_T, else 0. Conduction starts at the phase
     * theta0 = asin(V_T / E) of each half period, so it conducts the
     * fraction (pi - 2 theta0) / pi of the time, and the mean charging
     * current is (2 / (pi R)) (E cos theta0 - V_T (pi/2 - theta0)).
     * E = 1.257 V, V_b = 0.5 V, V_f = 0.1 V, R = 1.1 ohm: theta0 = 0.591 rad.
     * The run has the coil's time constant tau = L / R (the current lags the
     * EMF): the conduction fraction tends to the closed form as tau -> 0
     * (measured 0.62764, 0.62473, 0.62397 at tau = 1e-4, 2e-5, 2.5e-6 s
     * against 0.62387: the error shrinks with tau; within 3e-3 at the
     * smallest), the mean current is within 3e-4 at every tau (measured
     * -1.1e-4, +5e-7, +5e-6), and the step converges at fixed tau (dt =
     * tau / 10 vs tau / 20 within 0.1 %:
     * the diodes' switching is solved implicitly in each step,
     * solve/newmark.c bridge_solve, not located by refining the step). */
    const double w = 2 * EEHT_PI * 20, E = 10 * 10 * 1e-4 * w, Vb = 0.5, Vf = 0.1, Ri = 1.0, Rb = 0.1;
    const double VT = Vb + 2 * Vf, R = Ri + Rb, th = asin(VT / E);
    const double frac = (EEHT_PI - 2 * th) / EEHT_PI, imean = 2 / (EEHT_PI * R) * (E * cos(th) - VT * (EEHT_PI / 2 - th));
    const double taus[3] = {1e-4, 2e-5, 2.5e-6};
    double err_f[3];
    for (int k = 0; k < 3; k++) {
        battery_run b = battery(taus[k], taus[k] / 10, E, w, Vb, Vf, Ri, Rb);
        err_f[k] = b.frac - frac;
        printf("battery, tau %g s: mean current %.6g A (closed form %.6g, rel %+.2e), conduction %.5f (closed form "
               "%.5f)\n",
               taus[k], b.mean_i, imean, b.mean_i / imean - 1, b.frac, frac);
        ck_assert_double_eq_tol(b.mean_i, imean, 3e-4 * imean);
        if (k == 2) ck_assert_double_eq_tol(b.frac, frac, 3e-3);
    }
    /* converging in tau: the conduction error shrinks with it */
    ck_assert_double_lt(fabs(err_f[1]), fabs(err_f[0]));
    ck_assert_double_lt(fabs(err_f[2]), fabs(err_f[1]));
    /* converging in the step at fixed tau */
    battery_run b1 = battery(2e-5, 2e-6, E, w, Vb, Vf, Ri, Rb), b2 = battery(2e-5, 1e-6, E, w, Vb, Vf, Ri, Rb);
    printf("battery, tau 2e-5 s: dt 2e-6 s %.8g A, dt 1e-6 s %.8g A\n", b1.mean_i, b2.mean_i);
    ck_assert_double_eq_tol(b1.mean_i, b2.mean_i, 1e-3 * b2.mean_i);
}
END_TEST

START_TEST(ideal_bridge_is_the_resistor)
{
    /* With V_f = 0 and a capacitor too small to smooth anything (R_leak C =
     * 1e-9 s against dt = 1e-5 s) across a leakage R_leak = R_load, the
     * bridge only folds the current's sign: the coil sees the resistor
     * R_load whatever the polarity, so the energy into the store equals the
     * energy the resistive circuit puts into R_load, R_l / (R_i + R_l) x
     * energy, and the lever moves the same. Two-way and one-way, the
     * default passage with B l = 10 N/A, L = 1 mH, R_i = R_l = 1 ohm;
     * relative 1e-5 (measured 4e-8: the capacitor's backward Euler step
     * leaves R C / dt ~ 1e-4 of its voltage lagging, on a current near
     * zero at the switching). conversion_efficiency
     * compares with the matched load of the same EMF, e^2 / (4 R_i): R_l =
     * R_i takes e^2 R_l / (R_i + R_l)^2 = e^2 / (4 R_i), efficiency 1 for L ->
     * 0; the coil's 1 mH lowers it slightly (measured 0.989). */
    for (int ow = 0; ow < 2; ow++) {
        eeh_params p;
        eeh_params_default(&p);
        if (ow) SET(&p, "eeh.coupling", "one_way");
        SET(&p, "harvester.Bl", "10");
        SET(&p, "harvester.L", "1e-3");
        SET(&p, "harvester.R_internal", "1");
        SET(&p, "harvester.R_load", "1");
        SET(&p, "solver.dt", "1e-5");
        eeh_evaluator *ev = NULL;
        eeh_error err = {0};
        ck_assert_int_eq(eeh_evaluator_create(&ev, &err), EEH_OK);
        eeh_summary sr, sb;
        ck_assert_msg(eeh_evaluate(ev, &p, NULL, &sr, &err) == EEH_OK, "%s", err.msg);
        SET(&p, "harvester.circuit", "bridge");
        SET(&p, "harvester.diode_vf", "0");
        SET(&p, "harvester.store_C", "1e-9");
        SET(&p, "harvester.store_R_leak", "1");
        ck_assert(!eeh_lever_is_linear(&p));
        ck_assert_msg(eeh_evaluate(ev, &p, NULL, &sb, &err) == EEH_OK, "%s", err.msg);
        double load = p.R_load / (p.R_internal + p.R_load) * sr.energy;
        printf("%s: resistive load energy %.8g J, bridge energy_stored %.8g J (rel %+.2e); stroke %.6g / %.6g m, "
               "efficiency %.4f\n",
               ow ? "one-way" : "two-way", load, sb.energy_stored, sb.energy_stored / load - 1, sr.stroke, sb.stroke,
               sb.conversion_efficiency);
        ck_assert_double_eq_tol(sb.energy_stored, load, 1e-5 * load);
        ck_assert_double_eq_tol(sb.stroke, sr.stroke, 2e-3 * sr.stroke);
        ck_assert(sb.conversion_efficiency > 0.97 && sb.conversion_efficiency < 1.0);
        eeh_evaluator_destroy(ev);
    }
}
END_TEST

START_TEST(bridge_input_checks)
{
    /* the bridge needs the coil current as a state and Newmark */
    eeh_params p;
    eeh_params_default(&p);
    SET(&p, "harvester.circuit", "bridge");
    eeh_error err = {0};
    ck_assert_int_eq(eeh_params_check(&p, &err), EEH_E_INPUT);
    ck_assert_ptr_nonnull(strstr(err.msg, "harvester.circuit"));
    SET(&p, "harvester.Bl", "10");
    SET(&p, "harvester.L", "1e-3");
    ck_assert_int_eq(eeh_params_check(&p, &err), EEH_OK);
    SET(&p, "solver.integrator", "cvode");
    ck_assert_int_eq(eeh_params_check(&p, &err), EEH_E_INPUT);
    ck_assert_ptr_nonnull(strstr(err.msg, "newmark"));
}
END_TEST

int main(void)
{
    Suite *s = suite_create("rectifier");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 600);
    tcase_add_test(tc, battery_conduction_closed_form);
    tcase_add_test(tc, shockley_against_rk4);
    tcase_add_test(tc, ideal_bridge_is_the_resistor);
    tcase_add_test(tc, bridge_input_checks);
    suite_add_tcase(s, tc);
    return eeht_run_suite(s);
}

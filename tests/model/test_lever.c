/* test_lever.c: the lever's finite elements against closed forms, and the
 * energy balance of the lever + harvester inside the coupled run. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "eeh/modes.h"
#include "eeh/sim.h"
#include "model/lever.h"
#include "model/model.h"
#include "observe/harvest.h"
#include "solve/integrator.h"
#include "testutil.h"

#define PI 3.14159265358979323846

/* ---- closed form: Euler-Bernoulli beam pinned at x = 0 and x = l_b,
 * free at x = L = l_b + l_a (no tip mass). With w1 = B sin bx + D sinh bx
 * on the near arm (w = w'' = 0 at 0) and w2 = A (cos - cosh) + B2 sin +
 * D2 sinh on the far arm (local coordinate, w2(0) = 0), the conditions
 * w1(l_b) = 0, w1' = w2', w1'' = w2'' at the hinge and w2'' = w2''' = 0 at
 * the free end give a 5 x 5 determinant in b, with b^4 = w^2 m / EI. */
static double det5(double a[5][5])
{
    double d = 1.0;
    for (int c = 0; c < 5; c++) {
        int piv = c;
        for (int r = c + 1; r < 5; r++)
            if (fabs(a[r][c]) > fabs(a[piv][c])) piv = r;
        if (a[piv][c] == 0.0) return 0.0;
        if (piv != c) {
            for (int k = 0; k < 5; k++) {
                double t = a[c][k];
                a[c][k] = a[piv][k];
                a[piv][k] = t;
            }
            d = -d;
        }
        d *= a[c][c];
        for (int r = c + 1; r < 5; r++) {
            double f = a[r][c] / a[c][c];
            for (int k = c; k < 5; k++) a[r][k] -= f * a[c][k];
        }
    }
    return d;
}

static double char_det(double b, double lb, double la)
{
    double sb = sin(b * lb), cb = cos(b * lb), shb = sinh(b * lb), chb = cosh(b * lb);
    double sa = sin(b * la), ca = cos(b * la), sha = sinh(b * la), cha = cosh(b * la);
    double a[5][5] = {{sb, shb, 0, 0, 0},
                      {cb, chb, 0, -1, -1},
                      {-sb, shb, 2, 0, 0},
                      {0, 0, -(ca + cha), -sa, sha},
                      {0, 0, sa - sha, -ca, cha}};
    return det5(a) / (chb * cha);
}

/* first nf roots b of the characteristic equation, as frequencies (Hz) */
static void closed_form(double EI, double mu, double lb, double la, double *f, int nf)
{
    double db = 0.002 / (lb + la), b = db, prev = char_det(b, lb, la);
    int k = 0;
    while (k < nf) {
        double b2 = b + db, cur = char_det(b2, lb, la);
        if ((prev < 0) != (cur < 0)) {
            double lo = b, hi = b2, flo = prev;
            for (int it = 0; it < 100; it++) {
                double mid = 0.5 * (lo + hi), fm = char_det(mid, lb, la);
                if ((fm < 0) == (flo < 0)) {
                    lo = mid;
                    flo = fm;
                } else {
                    hi = mid;
                }
            }
            double r = 0.5 * (lo + hi);
            f[k++] = r * r * sqrt(EI / mu) / (2 * PI);
        }
        b = b2;
        prev = cur;
    }
}

START_TEST(frequencies_match_closed_form)
{
    /* Reference: the closed-form characteristic equation above (same beam,
     * same supports). Tolerance 1 % for the first three modes with the
     * default 16 elements (issue 3, verification 2); refinement to 32
     * elements changes them by < 0.5 %. Ratios 2, 5 and 10 cover a long and
     * a short near arm (2 to 5 elements there). */
    const double ratios[3] = {2.0, 5.0, 10.0};
    for (int r = 0; r < 3; r++) {
        eeh_params p;
        eeh_params_default(&p);
        p.lever_ratio = ratios[r];
        p.lever_EI = 1.0e3;
        p.lever_mass = 5.0;
        double fe[3], fine[3], cf[3];
        eeh_error err = {0};
        ck_assert_msg(eeh_lever_modes(&p, fe, 3, &err) == EEH_OK, "%s", err.msg);
        p.lever_elements = 32;
        ck_assert_msg(eeh_lever_modes(&p, fine, 3, &err) == EEH_OK, "%s", err.msg);
        closed_form(p.lever_EI, p.lever_mass, p.lever_lb, p.lever_ratio * p.lever_lb, cf, 3);
        for (int i = 0; i < 3; i++) {
            printf("r_l = %g mode %d: FE %.6g Hz, closed form %.6g Hz (%.3g %%), refined %.6g Hz (%.3g %%)\n",
                   ratios[r], i + 1, fe[i], cf[i], 100 * (fe[i] / cf[i] - 1), fine[i], 100 * (fine[i] / fe[i] - 1));
            ck_assert_double_le(fabs(fe[i] / cf[i] - 1), 0.01);
            ck_assert_double_le(fabs(fine[i] / fe[i] - 1), 0.005);
        }
    }
}
END_TEST

START_TEST(section_form)
{
    /* Section form: EI = E b h^3 / 12, m_l = rho b h (exact); a lever given
     * by the same EI and m_l directly has the same frequencies (exact). */
    eeh_params p;
    eeh_params_default(&p);
    p.lever_E = 2.0e11;
    p.lever_width = 0.04;
    p.lever_height = 0.012;
    p.lever_density = 7850;
    double EI, mu, W;
    eeh_lever_section(&p, &EI, &mu, &W);
    ck_assert_double_eq_tol(EI, 2.0e11 * 0.04 * pow(0.012, 3) / 12, 1e-9 * EI);
    ck_assert_double_eq_tol(mu, 7850 * 0.04 * 0.012, 1e-12);
    ck_assert_double_eq_tol(W, 0.04 * 0.012 * 0.012 / 6, 1e-18);
    double f1[2], f2[2];
    eeh_error err = {0};
    ck_assert_int_eq(eeh_lever_modes(&p, f1, 2, &err), EEH_OK);
    p.lever_E = 0;
    p.lever_EI = EI;
    p.lever_mass = mu;
    ck_assert_int_eq(eeh_lever_modes(&p, f2, 2, &err), EEH_OK);
    ck_assert_double_eq_tol(f1[0], f2[0], 1e-9 * f2[0]);
    ck_assert_double_eq_tol(f1[1], f2[1], 1e-9 * f2[1]);
}
END_TEST

START_TEST(stress_from_moment)
{
    /* Section form: stress_max = max |M| c / I = max |M| / W over the window,
     * M from the element curvature EI w'' (exact consistency with the
     * recorded M_lever channel); a steel 40 x 12 mm bar with the default arms. */
    eeh_params p;
    eeh_params_default(&p);
    p.irr_kind = EEH_IRR_NONE;
    p.vehicle_kind = EEH_VEH_LOADS;
    p.lever_E = 2.0e11;
    p.lever_width = 0.04;
    p.lever_height = 0.012;
    eeh_trace tr = {0};
    eeh_summary s;
    eeh_error err = {0};
    ck_assert_msg(eeh_run(&p, &tr, &s, &err) == EEH_OK, "%s", err.msg);
    int cM = eeh_trace_channel(&tr, "M_lever"), ct = eeh_trace_channel(&tr, "t");
    ck_assert_int_ge(cM, 0);
    double mmax = 0;
    for (size_t i = 0; i < tr.n_samples; i++) {
        double t = eeh_trace_at(&tr, i, ct);
        if (t >= s.window_start - 1e-12 && t <= s.window_end + 1e-12 && eeh_trace_at(&tr, i, cM) > mmax)
            mmax = eeh_trace_at(&tr, i, cM);
    }
    double EI, mu, W;
    eeh_lever_section(&p, &EI, &mu, &W);
    printf("section lever: stress_max %.4g Pa (max moment %.4g N m)\n", s.stress_max, mmax);
    ck_assert_double_gt(mmax, 0);
    ck_assert_double_eq_tol(s.stress_max, mmax / W, 1e-12 * s.stress_max);
    eeh_trace_destroy(&tr);
}
END_TEST

/* ---- energy balance over a passage ----
 * The coupled run is recorded; the lever alone (eeh_lever_model_create, the
 * same elements) gives the lever's own matrices, so that
 *   g = M_L a + C_L v + K_L q  (rows 0 = rail, 1 = slab/coil)
 * is the force the rail and slab exert on the lever + harvester, and
 *   W_in = int (v_rail g_0 + v_slab g_1) dt
 * must equal harvested energy + structural dissipation + change of lever
 * energy (kinetic + strain, + L I^2 / 2 with an inductance). */
typedef struct erec {
    const eeh_model *m, *lm;
    size_t *map;    /* lever-model DOF -> coupled-model DOF */
    double *x, *xv, *xa, *tmp, *tmp2;
    double t_prev, Pin_prev, Ph_prev, Ps_prev;
    double W_in, E_h, D_s, E0, E1;
    int n_samples;
} erec;

static double quad(const eeh_model *lm, const double *A, const double *x, double *tmp)
{
    eeh_sky_mul(&lm->prof, A, x, tmp);
    double s = 0;
    for (size_t i = 0; i < lm->n; i++) s += x[i] * tmp[i];
    return s;
}

static int esample(void *ctx, double t, const double *q, const double *v, const double *a, const double *P,
                   const eeh_cgeom *g)
{
    (void)P;
    (void)g;
    erec *r = ctx;
    const eeh_model *lm = r->lm;
    size_t n = lm->n;
    for (size_t i = 0; i < n; i++) {
        size_t d = r->map[i];
        r->x[i] = d == EEH_NONE ? 0 : q[d];
        r->xv[i] = d == EEH_NONE ? 0 : v[d];
        r->xa[i] = d == EEH_NONE ? 0 : a[d];
    }
    /* interface forces g_0, g_1 */
    double g01[2] = {0, 0};
    const double *A[3] = {lm->M, lm->C, lm->K};
    const double *X[3] = {r->xa, r->xv, r->x};
    for (int k = 0; k < 3; k++) {
        eeh_sky_mul(&lm->prof, A[k], X[k], r->tmp);
        g01[0] += r->tmp[0];
        g01[1] += r->tmp[1];
    }
    double Pin = r->xv[0] * g01[0] + r->xv[1] * g01[1];
    eeh_harv_sample hs;
    eeh_harvester_sample(r->m, &r->m->att[0], q, v, &hs);
    /* mechanical velocities only (charge velocity = current left out) */
    memcpy(r->tmp2, r->xv, n * sizeof *r->tmp2);
    double LI2 = 0;
    if (lm->att[0].charge_dof != EEH_NONE) {
        r->tmp2[lm->att[0].charge_dof] = 0;
        LI2 = 0.5 * lm->p.inductance * r->xv[lm->att[0].charge_dof] * r->xv[lm->att[0].charge_dof];
    }
    double Cmech = quad(lm, lm->C, r->tmp2, r->tmp);
    double Ps = lm->att[0].charge_dof != EEH_NONE ? Cmech : Cmech - lm->att[0].Cl * hs.v_rel * hs.v_rel; /* structural only */
    double E = 0.5 * quad(lm, lm->M, r->tmp2, r->tmp) + 0.5 * quad(lm, lm->K, r->x, r->tmp) + LI2;
    if (r->n_samples == 0) {
        r->E0 = E;
    } else {
        double dt = t - r->t_prev;
        r->W_in += 0.5 * dt * (Pin + r->Pin_prev);
        r->E_h += 0.5 * dt * (hs.power + r->Ph_prev);
        r->D_s += 0.5 * dt * (Ps + r->Ps_prev);
    }
    r->E1 = E;
    r->t_prev = t;
    r->Pin_prev = Pin;
    r->Ph_prev = hs.power;
    r->Ps_prev = Ps;
    r->n_samples++;
    return 0;
}

static void energy_case(double Bl, double L, double dt)
{
    eeh_params p;
    eeh_params_default(&p);
    p.irr_kind = EEH_IRR_HARMONIC; /* some excitation beyond the moving loads */
    p.irr_amplitude = 5e-5;
    p.irr_wavelength = 2.4;
    p.vehicle_kind = EEH_VEH_LOADS; /* four constant loads: shorter and cheaper than the car, same claim */
    p.lever_EI = 1.29e4;
    p.lever_loss = 0.05;
    p.lever_tip_mass = 0.2;
    p.Bl = Bl;
    p.inductance = L;
    p.dt = dt;
    eeh_error err = {0};
    eeh_model *m = NULL, *lm = NULL;
    ck_assert_msg(eeh_model_create(&p, &m, &err) == EEH_OK, "%s", err.msg);
    ck_assert_msg(eeh_lever_model_create(&p, &lm, &err) == EEH_OK, "%s", err.msg);
    ck_assert_int_eq(m->att[0].ndof, lm->att[0].ndof);
    erec r = {0};
    r.m = m;
    r.lm = lm;
    size_t n = lm->n;
    r.map = malloc(n * sizeof *r.map);
    r.x = malloc(n * sizeof(double));
    r.xv = malloc(n * sizeof(double));
    r.xa = malloc(n * sizeof(double));
    r.tmp = malloc(n * sizeof(double));
    r.tmp2 = malloc(n * sizeof(double));
    r.map[0] = m->node_dof[m->obs_node];
    r.map[1] = m->att[0].base_dof;
    for (size_t i = 2; i < n; i++) r.map[i] = m->att[0].first_dof + (i - 2);
    double *q0 = malloc(m->n * sizeof *q0), P0[4];
    ck_assert_int_eq(eeh_model_static(m, q0, P0, &err), EEH_OK);
    eeh_observer obs = {&r, esample};
    size_t steps;
    ck_assert_msg(eeh_newmark_run(m, q0, NULL, P0, &obs, &steps, &err) == EEH_OK, "%s", err.msg);
    double rhs = r.E_h + r.D_s + (r.E1 - r.E0);
    printf("energy (Bl %g, L %g, dt %g): W_in %.6g J = harvested %.6g + structural %.6g + dE %.6g (residual %.3g %%)\n",
           Bl, L, dt, r.W_in, r.E_h, r.D_s, r.E1 - r.E0, 100 * (r.W_in - rhs) / r.W_in);
    /* Reference: energy conservation of the lever + harvester; tolerance
     * 1 % of the work done on it (issue 3, verification 3); the residual is
     * the trapezoidal quadrature of the sampled powers, O(dt^2). */
    ck_assert_double_gt(r.E_h, 0);
    ck_assert_double_gt(r.D_s, 0);
    ck_assert_double_le(fabs(r.W_in - rhs), 0.01 * fabs(r.W_in));
    free(r.map);
    free(r.x);
    free(r.xv);
    free(r.xa);
    free(r.tmp);
    free(r.tmp2);
    free(q0);
    eeh_model_destroy(m);
    eeh_model_destroy(lm);
}

START_TEST(energy_balance_damper) { energy_case(0.0, 0.0, 1e-4); }
END_TEST

START_TEST(energy_balance_circuit)
{
    /* physical harvester with a coil inductance (the current is a state):
     * checks the signs of the circuit couplings */
    energy_case(10.0, 2e-3, 1e-4);
}
END_TEST

/* An array's levers are one lever: each lever attachment's stiffness-
 * proportional damping eta = loss / w_1 (lever_place) must equal the one
 * from the lever's own eigen-solve (eeh_lever_freqs), bit for bit, also for
 * the harvesters after the first that share the first one's solve. */
START_TEST(array_levers_share_damping)
{
    eeh_params p;
    eeh_params_default(&p);
    SET(&p, "eeh.mount", "lever");
    SET(&p, "eeh.count", "3");
    SET(&p, "lever.loss_factor", "0.02");
    double f1;
    eeh_error err = {0};
    ck_assert_msg(eeh_lever_freqs(&p, &f1, 1, &err) == EEH_OK, "%s", err.msg);
    double eta = p.lever_loss / (2 * PI * f1);
    eeh_model *m;
    ck_assert_msg(eeh_model_create(&p, &m, &err) == EEH_OK, "%s", err.msg);
    int levers = 0;
    for (size_t i = 0; i < m->n_att; i++)
        if (m->att[i].ops == &eeh_lever_ops) {
            ck_assert_msg(m->att[i].eta == eta, "lever %zu: eta %.17g, its eigen-solve gives %.17g", i, m->att[i].eta, eta);
            levers++;
        }
    ck_assert_int_eq(levers, 3);
    ck_assert(eta > 0);
    eeh_model_destroy(m);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("lever");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, frequencies_match_closed_form);
    tcase_add_test(tc, section_form);
    tcase_add_test(tc, stress_from_moment);
    tcase_add_test(tc, energy_balance_damper);
    tcase_add_test(tc, energy_balance_circuit);
    tcase_add_test(tc, array_levers_share_damping);
    suite_add_tcase(s, tc);
    return eeht_run_suite(s);
}

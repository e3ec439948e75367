/* test_lever_mode.c: the first damped lever mode (eeh_lever_damped_mode:
 * lever_zeta, lever_modal_mass) against a free decay of the same lever in
 * the time domain and against the closed form of a tip-mass-dominated
 * lever; and the summary's band_share against the PAF reference run's
 * own trace. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "eeh/evaluate.h"
#include "eeh/modes.h"
#include "eeh/sim.h"
#include "model/lever.h"
#include "model/model.h"
#include "model/spectrum.h"
#include "testutil.h"

#define PI EEHT_PI

/* The lever alone's free DOFs (rail, DOF 0, and hinge, DOF 1, held):
 * dense M, C, K (column-major nf x nf) and the far end's index. */
typedef struct sub {
    size_t nf;
    int tip;
    double *M, *C, *K;
} sub;

static void sub_get(const eeh_params *p, sub *s)
{
    eeh_model *m;
    eeh_error err = {0};
    ck_assert_msg(eeh_lever_model_create(p, &m, &err) == EEH_OK, "%s", err.msg);
    double *D[3] = {eeht_dense(m, m->M), eeht_dense(m, m->C), eeht_dense(m, m->K)};
    size_t n = m->n, nf = n - 2;
    s->nf = nf;
    s->tip = (int)m->att[0].tip_dof - 2;
    double **out[3] = {&s->M, &s->C, &s->K};
    for (int t = 0; t < 3; t++) {
        *out[t] = malloc(nf * nf * sizeof(double));
        for (size_t j = 0; j < nf; j++)
            for (size_t i = 0; i < nf; i++) (*out[t])[i + j * nf] = D[t][(i + 2) + (j + 2) * n];
        free(D[t]);
    }
    eeh_model_destroy(m);
}

static void sub_free(sub *s) { free(s->M), free(s->C), free(s->K); }

static void matvec(size_t n, const double *A, const double *x, double *y)
{
    for (size_t i = 0; i < n; i++) y[i] = 0;
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < n; i++) y[i] += A[i + j * n] * x[j];
}

/* inverse of A (column-major n x n) by eeht_gauss_solve on each unit vector */
static double *inverse(size_t n, const double *A)
{
    double *X = malloc(n * n * sizeof *X), *W = malloc(n * n * sizeof *W);
    for (size_t j = 0; j < n; j++) {
        memcpy(W, A, n * n * sizeof *W);
        double *col = X + j * n;
        for (size_t i = 0; i < n; i++) col[i] = i == j ? 1.0 : 0.0;
        ck_assert_int_eq(eeht_gauss_solve(n, W, col), 0);
    }
    free(W);
    return X;
}

/* Free decay of the lever released from its first undamped mode shape (by
 * inverse iteration on K, M: independent of the library's eigen-solve),
 * integrated by Newmark's average acceleration (no numerical damping;
 * period error (w dt)^2 / 12 = 1e-6 at 2000 steps per period), with the
 * log decrement of the far end's successive maxima after the first cycle
 * (the higher modes the real shape excites have died out by then):
 * zeta = delta / sqrt(4 pi^2 + delta^2), f_n = f_d / sqrt(1 - zeta^2). */
static void free_decay(const eeh_params *p, double f_guess, double *zeta, double *fn)
{
    sub s;
    sub_get(p, &s);
    size_t n = s.nf;
    double *q = calloc(n, sizeof *q), *v = calloc(n, sizeof *v), *a = calloc(n, sizeof *a), *r = malloc(n * sizeof *r),
           *t1 = malloc(n * sizeof *t1), *t2 = malloc(n * sizeof *t2);
    /* inverse iteration x <- K^-1 M x on the mechanical DOFs (the circuit's
     * charge, the last DOF with harvester.L > 0, starts at 0) */
    size_t nm = n - (p->Bl > 0 && p->inductance > 0 ? 1 : 0);
    double *Km = malloc(nm * nm * sizeof *Km), *Mm = malloc(nm * nm * sizeof *Mm);
    for (size_t j = 0; j < nm; j++)
        for (size_t i = 0; i < nm; i++) Km[i + j * nm] = s.K[i + j * n], Mm[i + j * nm] = s.M[i + j * n];
    double *Ki = inverse(nm, Km);
    for (size_t i = 0; i < nm; i++) q[i] = 1.0;
    for (int it = 0; it < 200; it++) {
        matvec(nm, Mm, q, t1);
        matvec(nm, Ki, t1, q);
        double big = 0;
        for (size_t i = 0; i < nm; i++) big = fmax(big, fabs(q[i]));
        for (size_t i = 0; i < nm; i++) q[i] /= big;
    }
    free(Ki), free(Km), free(Mm);
    double T = 1.0 / f_guess, dt = T / 2000.0, beta = 0.25, gam = 0.5;
    /* a0 = M^-1 (-C v0 - K q0) */
    double *Mi = inverse(n, s.M);
    matvec(n, s.K, q, t1);
    for (size_t i = 0; i < n; i++) t1[i] = -t1[i];
    matvec(n, Mi, t1, a);
    free(Mi);
    double *Ke = malloc(n * n * sizeof *Ke);
    for (size_t k = 0; k < n * n; k++) Ke[k] = s.K[k] + gam / (beta * dt) * s.C[k] + 1.0 / (beta * dt * dt) * s.M[k];
    double *Kei = inverse(n, Ke);
    free(Ke);
    int np = 0;
    double pk_t[16], pk_x[16], x_2 = NAN, x_1 = q[s.tip];
    long steps = (long)(6.0 * T / dt);
    for (long st = 1; st <= steps && np < 16; st++) {
        for (size_t i = 0; i < n; i++) {
            t1[i] = q[i] / (beta * dt * dt) + v[i] / (beta * dt) + (0.5 / beta - 1.0) * a[i];
            t2[i] = gam / (beta * dt) * q[i] + (gam / beta - 1.0) * v[i] + dt * (0.5 * gam / beta - 1.0) * a[i];
        }
        matvec(n, s.M, t1, r);
        matvec(n, s.C, t2, t1);
        for (size_t i = 0; i < n; i++) r[i] += t1[i];
        matvec(n, Kei, r, t1); /* q_new */
        for (size_t i = 0; i < n; i++) {
            double an = (t1[i] - q[i]) / (beta * dt * dt) - v[i] / (beta * dt) - (0.5 / beta - 1.0) * a[i];
            v[i] += dt * ((1.0 - gam) * a[i] + gam * an);
            a[i] = an;
            q[i] = t1[i];
        }
        double x0 = q[s.tip];
        /* a maximum at the previous sample: parabola through three */
        if (!isnan(x_2) && x_1 > x_2 && x_1 >= x0 && x_1 > 0) {
            double den = x_2 - 2 * x_1 + x0, u = 0.5 * (x_2 - x0) / den;
            pk_t[np] = ((double)(st - 1) + u) * dt;
            pk_x[np] = x_1 - 0.25 * (x_2 - x0) * u;
            np++;
        }
        x_2 = x_1;
        x_1 = x0;
    }
    ck_assert_msg(np >= 4, "free decay: %d maxima", np);
    /* maxima 1 -> 3 (the first after one cycle) */
    double delta = log(pk_x[1] / pk_x[3]) / 2.0, Td = (pk_t[3] - pk_t[1]) / 2.0;
    *zeta = delta / sqrt(4 * PI * PI + delta * delta);
    *fn = 1.0 / Td / sqrt(1.0 - *zeta * *zeta);
    free(q), free(v), free(a), free(r), free(t1), free(t2), free(Kei);
    sub_free(&s);
}

static void decay_case(const char *what, eeh_params *p)
{
    eeh_lever_mode lm;
    eeh_error err = {0};
    ck_assert_msg(eeh_lever_damped_mode(p, &lm, &err) == EEH_OK, "%s", err.msg);
    double z, fn;
    free_decay(p, lm.f1, &z, &fn);
    double est = eeh_harvester_Cl(p) / (2 * lm.modal_mass * 2 * PI * lm.f1) + p->lever_loss / 2;
    printf("%s: f1 %.5g Hz, modal mass %.5g kg; damped mode f_n %.5g Hz zeta %.5g; free decay f_n %.5g Hz zeta %.5g "
           "(%+.3g %%); modal estimate C_l/(2 m w1) + loss/2 = %.5g\n",
           what, lm.f1, lm.modal_mass, lm.fn, lm.zeta, fn, z, 100 * (lm.zeta / z - 1), est);
    /* the eigenvalue and the free decay of the same lever: the same mode,
     * so equal to the decay's measurement error (Newmark's 1e-6 period
     * error, the higher modes' residue after a cycle): 0.5 % */
    ck_assert_double_le(fabs(lm.zeta / z - 1), 0.005);
    ck_assert_double_le(fabs(lm.fn / fn - 1), 0.005);
    /* the first-order modal estimate the docs use (eeh-coupling.md): within
     * 3 % while zeta is small (the harvester's non-proportional damping
     * couples the modes at second order) */
    ck_assert_double_le(fabs(lm.zeta / est - 1), 0.03);
}

START_TEST(zeta_matches_free_decay)
{
    /* the default lever (issue 19: zeta ~ 0.20, f1 ~ 36.9 Hz, m ~ 1.1 kg) */
    eeh_params p;
    eeh_params_default(&p);
    SET(&p, "eeh.mount", "lever");
    decay_case("default lever", &p);
    /* a lightly damped one: heavy far end (the paper_train kind of lever) */
    SET(&p, "lever.mass", "5");
    SET(&p, "lever.tip_mass", "10");
    SET(&p, "lever.lb", "0.075");
    SET(&p, "lever.loss_factor", "0.001");
    decay_case("tip 10 kg, l_b 0.075 m, loss 0.001", &p);
    /* the harvester as a circuit with its inductance (a charge DOF) */
    eeh_params_default(&p);
    SET(&p, "eeh.mount", "lever");
    SET(&p, "harvester.Bl", "20");
    SET(&p, "harvester.L", "0.005");
    eeh_lever_mode lm;
    eeh_error err = {0};
    ck_assert_msg(eeh_lever_damped_mode(&p, &lm, &err) == EEH_OK, "%s", err.msg);
    double z, fn;
    free_decay(&p, lm.f1, &z, &fn);
    printf("circuit B l 20 N/A, R 2 ohm, L 5 mH: damped mode f_n %.5g Hz zeta %.5g; free decay f_n %.5g Hz zeta %.5g\n", lm.fn,
           lm.zeta, fn, z);
    ck_assert_double_le(fabs(lm.zeta / z - 1), 0.005);
    ck_assert_double_le(fabs(lm.fn / fn - 1), 0.005);
    /* overdamped: C_l = 3000 N s/m > 2 m w1 = 510 N s/m holds the far end;
     * the first oscillating mode is then the held lever's, above f1
     * (docs/eeh-coupling.md): a finite zeta < 1 at f_n > f1 */
    eeh_params_default(&p);
    SET(&p, "eeh.mount", "lever");
    SET(&p, "harvester.Cl", "3000");
    ck_assert_msg(eeh_lever_damped_mode(&p, &lm, &err) == EEH_OK, "%s", err.msg);
    printf("C_l 3000: f1 %.5g Hz; first oscillating damped mode f_n %.5g Hz zeta %.4g\n", lm.f1, lm.fn, lm.zeta);
    ck_assert(lm.zeta > 0 && lm.zeta < 1 && lm.fn > lm.f1);
}
END_TEST

/* Closed form: the lever is a beam pinned at the rail (x = 0) and the hinge
 * (x = a = l_b) with an overhang c = l_a to the far end. Under a far-end
 * load P the deflection (positive with the tip) is
 *   -P c x (a^2 - x^2) / (6 EI a)          0 <= x <= a
 *   P s (2 a c + 3 c s - s^2) / (6 EI)     s = x - a, 0 <= s <= c
 * (tip: P c^2 (a + c) / (3 EI)). With a tip mass M_t that dominates the
 * lever's own mass, the first mode is that static shape psi (psi_tip = 1),
 * so the far-end modal mass is Rayleigh's M_t + m_l int psi^2 dx and
 * f1 = sqrt(3 EI / (c^2 (a + c)) / m) / 2 pi. */
static double psi(double x, double a, double c)
{
    double tip = c * c * (a + c) / 3.0;
    if (x <= a) return -c * x * (a * a - x * x) / (6.0 * a) / tip;
    double s = x - a;
    return s * (2 * a * c + 3 * c * s - s * s) / 6.0 / tip;
}

static void rayleigh(const eeh_params *p, double *m, double *f)
{
    double a = p->lever_lb, c = p->lever_ratio * p->lever_lb, L = a + c;
    int N = 20000; /* Simpson on the polynomial pieces: exact to rounding */
    double sum = 0, h = L / N;
    for (int i = 0; i <= N; i++) {
        double x = i * h, w = (i == 0 || i == N) ? 1 : (i % 2 ? 4 : 2), y = psi(x, a, c);
        sum += w * y * y;
    }
    *m = p->lever_tip_mass + p->lever_mass * sum * h / 3.0;
    *f = sqrt(3.0 * p->lever_EI / (c * c * (a + c)) / *m) / (2 * PI);
}

START_TEST(modal_mass_tip_dominated)
{
    /* independent method first: the default lever (no tip mass), its first
     * mode by LAPACK dsygv (eeht_eig, M-orthonormal vectors) on the same
     * matrices: 1 / phi_tip^2 to 1e-8 (the eigenvector's rounding) */
    {
        eeh_params p;
        eeh_params_default(&p);
        SET(&p, "eeh.mount", "lever");
        sub s;
        sub_get(&p, &s);
        int n = (int)s.nf;
        double *lam = malloc((size_t)n * sizeof *lam);
        ck_assert_int_eq(eeht_eig(n, s.K, s.M, lam), 0);
        double m_ref = 1.0 / (s.K[s.tip] * s.K[s.tip]); /* column 0 = mode 1 */
        eeh_lever_mode lm;
        eeh_error err = {0};
        ck_assert_msg(eeh_lever_damped_mode(&p, &lm, &err) == EEH_OK, "%s", err.msg);
        printf("default lever: modal mass %.12g kg, dsygv %.12g kg (%.3g)\n", lm.modal_mass, m_ref, lm.modal_mass / m_ref - 1);
        ck_assert_double_le(fabs(lm.modal_mass / m_ref - 1), 1e-8);
        ck_assert_double_le(fabs(lm.f1 / (sqrt(lam[0]) / (2 * PI)) - 1), 1e-10);
        free(lam);
        sub_free(&s);
    }
    const struct {
        double mass, tip, tol;
    } cs[] = {
        /* m_l L / M_t = 0.019: Rayleigh's error is second order in it (measured
         * 1e-6), 1e-4 */
        {0.2, 10.0, 1e-4},
        /* m_l L / M_t = 0.47 (the paper_train kind of lever; measured 5e-4): 0.2 % */
        {5.0, 10.0, 0.002},
    };
    for (size_t k = 0; k < sizeof cs / sizeof cs[0]; k++) {
        eeh_params p;
        eeh_params_default(&p);
        SET(&p, "eeh.mount", "lever");
        p.lever_mass = cs[k].mass;
        p.lever_tip_mass = cs[k].tip;
        eeh_lever_mode lm;
        eeh_error err = {0};
        ck_assert_msg(eeh_lever_damped_mode(&p, &lm, &err) == EEH_OK, "%s", err.msg);
        double m, f;
        rayleigh(&p, &m, &f);
        printf("m_l %g kg/m, tip %g kg: modal mass %.6g kg (Rayleigh %.6g, %+.3g %%), f1 %.6g Hz (Rayleigh %.6g, "
               "%+.3g %%)\n",
               cs[k].mass, cs[k].tip, lm.modal_mass, m, 100 * (lm.modal_mass / m - 1), lm.f1, f, 100 * (lm.f1 / f - 1));
        ck_assert_double_le(fabs(lm.modal_mass / m - 1), cs[k].tol);
        ck_assert_double_le(fabs(lm.f1 / f - 1), cs[k].tol);
        /* the modal mass and f1 define the far end's modal stiffness; Rayleigh's
         * f is an upper bound (the exact mode lowers the quotient) */
        ck_assert_double_le(lm.f1, f * (1 + 1e-9));
    }
}
END_TEST

/* The summary's band_share is the PAF reference run's harvester velocity
 * (eeh.mount = rail, its v_tip over the window) integrated over the
 * lever's half-power band: recomputed here from that run's trace (the
 * reference run done by hand, the spectrum from its recorded channel). */
START_TEST(band_share_from_reference_trace)
{
    eeh_params p;
    eeh_params_default(&p);
    SET(&p, "eeh.mount", "lever");
    eeh_evaluator *ev;
    eeh_error err = {0};
    ck_assert_msg(eeh_evaluator_create(&ev, &err) == EEH_OK, "%s", err.msg);
    eeh_summary s, sr;
    eeh_trace tr = {0};
    ck_assert_msg(eeh_evaluate(ev, &p, NULL, &s, &err) == EEH_OK, "%s", err.msg);
    eeh_evaluator_destroy(ev);
    eeh_params pr = p;
    SET(&pr, "eeh.mount", "rail");
    eeh_summary_clear(&sr);
    ck_assert_msg(eeh_run(&pr, &tr, &sr, &err) == EEH_OK, "%s", err.msg);
    int ct = eeh_trace_channel(&tr, "t"), cv = eeh_trace_channel(&tr, "v_tip");
    ck_assert(ct >= 0 && cv >= 0);
    double *x = malloc(tr.n_samples * sizeof *x), t0 = NAN, t1 = NAN, var = 0, mean = 0;
    size_t n = 0;
    for (size_t i = 0; i < tr.n_samples; i++) {
        double t = eeh_trace_at(&tr, i, ct);
        if (t < s.window_start - 1e-12 || t > s.window_end + 1e-12) continue;
        if (!n) t0 = t;
        t1 = t;
        x[n++] = eeh_trace_at(&tr, i, cv);
    }
    for (size_t i = 0; i < n; i++) mean += x[i] / (double)n;
    for (size_t i = 0; i < n; i++) var += (x[i] - mean) * (x[i] - mean) / (double)n;
    double cdf[EEH_SPECTRUM_POINTS];
    ck_assert_msg(eeh_spectrum_cdf(x, n, (t1 - t0) / (double)(n - 1), cdf, &err) == EEH_OK, "%s", err.msg);
    eeh_lever_mode lm;
    ck_assert(eeh_lever_damped_mode(&p, &lm, &err) == EEH_OK);
    double lo, hi;
    eeh_lever_band(&lm, &lo, &hi);
    double share = eeh_band_share(cdf, lo, hi);
    printf("band %.4g .. %.4g Hz: band_share %.6g, from the reference trace %.6g; reference rms %.6g m/s "
           "(summary ref_vel_rms %.6g), its variance about the mean %.6g\n",
           lo, hi, s.band_share, share, sqrt(mean * mean + var), s.ref_vel_rms, var);
    /* the same samples, the same arithmetic: equal to rounding */
    ck_assert_double_eq_tol(s.band_share, share, 1e-12);
    ck_assert(s.lever_zeta == lm.zeta && s.lever_modal_mass == lm.modal_mass);
    /* the trace is the reference: its rms is the summary's ref_vel_rms */
    ck_assert_double_eq_tol(sqrt(mean * mean + var), s.ref_vel_rms, 1e-9 * s.ref_vel_rms);
    ck_assert(s.band_share > 0 && s.band_share < 1);
    free(x);
    eeh_trace_destroy(&tr);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("lever_mode");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, zeta_matches_free_decay);
    tcase_add_test(tc, modal_mass_tip_dominated);
    tcase_add_test(tc, band_share_from_reference_trace);
    suite_add_tcase(s, tc);
    return eeht_run_suite(s);
}

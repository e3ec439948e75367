/* oneway_fast.c: the fast exact path of the one-way lever run
 * (eeh.oneway_method = fast; auto where it applies).
 *
 * The one-way lever run (sim/oneway.c) is a linear time-invariant system
 * driven by a recorded input: no wheels, no sliding window, and for a
 * linear lever (resistive circuit, no end stops) no nonlinear element.
 * Newmark's recursion on it is then
 *     A0 a_{n+1} = f_{n+1} - C (v_n + cv a_n) - K (q_n + dt v_n + cq a_n),
 *     q_{n+1} = q_n + dt v_n + cq a_n + beta dt^2 a_{n+1},
 *     v_{n+1} = v_n + cv a_n + gamma dt a_{n+1},
 * the same recursion eeh_newmark_run steps (solve/newmark.c) with the same
 * A0 = M + gamma dt C + beta dt^2 K, factored by the same eeh_sky_factor_inv.
 * This file steps it on the lever's band: C, K and the factor L D L^T
 * copied once per design into dense diagonals (half-bandwidth 3 for the
 * beam lever once the prescribed rail and slab DOFs are taken out), and a
 * step is two passes over the rows (step3) with no index arrays, no
 * contact, window or end-stop machinery. The arithmetic is the same
 * recursion in another order: the two paths agree to round-off
 * (tests/sim/test_oneway_fast.c pins <= 1e-9 relative on every figure).
 *
 * Why not a modal or spectral solve (issue 24, measured): an exact modal
 * recursion needs the eigenvectors of the 2N x 2N step matrix (N = 32 free
 * DOFs on the default lever): LAPACK dgeev of 64 x 64 alone costs 0.7 ms
 * (bench/bench_oneway.c), about half of a whole time-stepped one-way
 * evaluation (3 888 steps), and the modal step itself (N complex modes fed
 * by 6 drive channels, 3-4 output projections over all modes) costs about
 * as many flops as the band step; the spectral solve of the previous
 * attempt (branch spectral) measured 5-61x slower than time stepping. At
 * the lever's size the band step is the cheaper exact method;
 * docs/eeh-coupling.md has the figures. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "model/lever.h"
#include "model/model.h"
#include "sim/companion.h"
#include "solve/integrator.h"

int eeh_oneway_fast_applies(const eeh_params *p, const char **why)
{
    const char *w = NULL;
    if (!eeh_lever_is_linear(p))
        w = eeh_lever_has_bridge(p) ? "the diode bridge (harvester.circuit = bridge) is nonlinear"
                                    : "the end stops (harvester.stroke_limit > 0) are nonlinear";
    else if (p->newmark_beta < 0.5 * p->newmark_gamma - 1e-12)
        w = "solver.beta < solver.gamma / 2 is only conditionally stable (its step check is time stepping's)";
    if (why) *why = w;
    return w == NULL;
}

/* the symmetric matrix A of profile pr by diagonals: out[d * n + i] =
 * A(i, i + d - b) for d = 0..2b (0 outside the matrix), so a product is
 * 2b + 1 sweeps over i with no reduction across lanes (vectorised) */
static void band_diags(const eeh_profile *pr, const double *A, size_t b, double *out)
{
    size_t n = pr->n, w = 2 * b + 1;
    for (size_t d = 0; d < w; d++)
        for (size_t i = 0; i < n; i++) {
            long j = (long)i + (long)d - (long)b;
            double *e = j >= 0 && (size_t)j < n ? eeh_sky_at(pr, (double *)A, i, (size_t)j) : NULL;
            out[d * n + i] = e ? *e : 0.0;
        }
}

/* The steps of a half-bandwidth-3 system (the beam lever) with the passes
 * fused so the independent work overlaps the sweeps' dependency chains
 * (each row of L y = r and L^T x = y waits on the row before: one
 * multiply-subtract on the chain): per row i, top down, r_i = f_i - (C vs
 * + K qs)_i and the forward sweep; bottom up, the backward sweep, the
 * corrector (a, q, v of the step) and the next step's predictors (qs, vs:
 * only row i's own are read before the next step). Arrays as in
 * eeh_oneway_fast_run: qs, vs padded by 3 zeros on both sides; the
 * diagonals Cb, Kb (7 of n), the factor's Lr, Ur (3 of n), dinv. */
static eeh_status step3(const eeh_model *m, size_t n, size_t nsteps, const double *restrict Cb,
                        const double *restrict Kb, const double *restrict Lr, const double *restrict Ur,
                        const double *restrict dinv, const double *restrict f0, double *restrict qs,
                        double *restrict vs, double *restrict r, double *restrict q, double *restrict v,
                        double *restrict a, const eeh_observer *obs, size_t *steps, eeh_error *err)
{
    const eeh_params *p = &m->p;
    const double dt = p->dt, beta = p->newmark_beta, gam = p->newmark_gamma;
    const double bdt2 = beta * dt * dt, gdt = gam * dt;
    const double cq = dt * dt * (0.5 - beta), cv = dt * (1.0 - gam);
    const double *l1 = Lr, *l2 = Lr + n, *l3 = Lr + 2 * n, *u1 = Ur, *u2 = Ur + n, *u3 = Ur + 2 * n;
    for (size_t i = 0; i < n; i++) {
        qs[i] = q[i] + dt * v[i] + cq * a[i];
        vs[i] = v[i] + cv * a[i];
    }
    for (size_t s = 1; s <= nsteps; s++) {
        double t = (double)s * dt;
        /* r starts as f0 + the model's force (the drive) */
        memcpy(r, f0, n * sizeof *r);
        if (m->force) m->force(m->force_ctx, t, r);
        const double *x = vs - 3, *y = qs - 3;
        double y1 = 0, y2 = 0, y3 = 0;
        for (size_t i = 0; i < n; i++) {
            double c = 0.0;
            for (size_t d = 0; d < 7; d++) c += Cb[d * n + i] * x[i + d] + Kb[d * n + i] * y[i + d];
            double z = (r[i] - c - l3[i] * y3 - l2[i] * y2) - l1[i] * y1;
            y3 = y2;
            y2 = y1;
            y1 = z;
            r[i] = z * dinv[i];
        }
        y1 = y2 = y3 = 0;
        int blown = 0;
        for (size_t i = n; i-- > 0;) {
            double ai = (r[i] - u3[i] * y3 - u2[i] * y2) - u1[i] * y1;
            y3 = y2;
            y2 = y1;
            y1 = ai;
            double qi = qs[i] + bdt2 * ai, vi = vs[i] + gdt * ai;
            a[i] = ai;
            q[i] = qi;
            v[i] = vi;
            qs[i] = qi + dt * vi + cq * ai;
            vs[i] = vi + cv * ai;
            blown |= !(fabs(qi) < 10.0); /* as eeh_state_bad */
        }
        *steps = s;
        if (blown) return eeh_fail(err, EEH_E_DIVERGED, "simulation diverged at t = %.6g s (dt = %g s)", t, dt);
        if (obs->sample(obs->ctx, t, q, v, a, NULL, NULL)) return EEH_OK;
    }
    return EEH_OK;
}

/* largest |i - j| of a nonzero of any of the matrices */
static size_t half_band(const eeh_profile *pr, const double *const *A, int nA)
{
    size_t b = 0;
    for (size_t j = 0; j < pr->n; j++)
        for (size_t i = pr->first[j]; i < j; i++)
            for (int k = 0; k < nA; k++)
                if (*eeh_sky_at(pr, (double *)A[k], i, j) != 0.0 && j - i > b) b = j - i;
    return b;
}

eeh_status eeh_oneway_fast_run(const eeh_model *m, const double *q0, const double *v0, const eeh_observer *obs,
                               size_t *steps, eeh_error *err)
{
    const eeh_params *p = &m->p;
    const size_t n = m->n;
    const double dt = p->dt, beta = p->newmark_beta, gam = p->newmark_gamma;
    const double bdt2 = beta * dt * dt, gdt = gam * dt;
    *steps = 0;
    if (m->n_wheels != 0 || !eeh_oneway_fast_applies(p, NULL))
        return eeh_fail(err, EEH_E_INPUT, "one-way fast path: not a linear lever run");
    const double *mats[3] = {m->M, m->C, m->K};
    /* the beam lever's half-bandwidth is 3 (node w, theta; the coil current
     * next to the tip): the arrays are for 3, a narrower band has zero
     * diagonals; a wider one is a lever model this path does not know */
    const size_t hb = half_band(&m->prof, mats, 3), b = 3, w = 2 * b + 1, np = n + 2 * b;
    if (hb > b)
        return eeh_fail(err, EEH_E_SOLVER, "one-way fast path: lever half-bandwidth %zu (more than 3)", hb);
    eeh_status st = EEH_OK;
    double *A0 = malloc((m->prof.nnz ? m->prof.nnz : 1) * sizeof *A0), *dinv = malloc(n * sizeof *dinv);
    double *Cb = malloc(n * w * sizeof *Cb), *Kb = malloc(n * w * sizeof *Kb);
    /* the factor by diagonals: Lr[(k-1) n + i] = L(i, i-k), Ur[(k-1) n + i] = L(i+k, i), k = 1..b */
    double *Lr = calloc(n * b + 1, sizeof *Lr), *Ur = calloc(n * b + 1, sizeof *Ur);
    /* padded by b zeros on both sides: x[-b .. n+b-1] */
    double *buf = calloc(5 * np, sizeof *buf);
    double *a = calloc(n ? n : 1, sizeof *a); /* a_n (not padded: only read element-wise); a_0 = 0 as Newmark */
    double *f0 = calloc(n ? n : 1, sizeof *f0);
    if (!A0 || !dinv || !Cb || !Kb || !Lr || !Ur || !buf || !a || !f0) {
        st = eeh_fail(err, EEH_E_NOMEM, "out of memory");
        goto done;
    }
    double *qs = buf + b, *vs = qs + np, *r = vs + np, *q = r + np, *v = q + np;
    for (size_t i = 0; i < m->prof.nnz; i++) A0[i] = m->M[i] + gdt * m->C[i] + bdt2 * m->K[i];
    size_t bad = eeh_sky_factor_inv(&m->prof, A0, dinv);
    if (bad) {
        st = eeh_fail(err, EEH_E_SOLVER, "Newmark: singular effective matrix at DOF %zu", bad - 1);
        goto done;
    }
    /* the factor has no fill outside the band of A0 (LDL^T keeps a band) */
    for (size_t j = 0; j < n; j++)
        for (size_t i = m->prof.first[j]; i < j; i++) {
            double l = *eeh_sky_at(&m->prof, A0, i, j); /* L(j, i) */
            if (j - i > b) {
                if (l != 0.0) {
                    st = eeh_fail(err, EEH_E_SOLVER, "one-way fast path: factor fill outside the band");
                    goto done;
                }
                continue;
            }
            Lr[(j - i - 1) * n + j] = l;
            Ur[(j - i - 1) * n + i] = l;
        }
    band_diags(&m->prof, m->C, b, Cb);
    band_diags(&m->prof, m->K, b, Kb);
    if (m->f0) memcpy(f0, m->f0, n * sizeof *f0);
    size_t nsteps;
    if (eeh_step_count(m->t_end, dt, &nsteps) != 0) {
        st = eeh_fail(err, EEH_E_INPUT, "run of %g s at solver.dt = %g s: more than %g steps", m->t_end, dt,
                      EEH_MAX_STEPS);
        goto done;
    }
    memcpy(q, q0, n * sizeof *q);
    if (v0) memcpy(v, v0, n * sizeof *v);
    if (obs->sample(obs->ctx, 0.0, q, v, a, NULL, NULL)) goto done;
    st = step3(m, n, nsteps, Cb, Kb, Lr, Ur, dinv, f0, qs, vs, r, q, v, a, obs, steps, err);
done:
    free(A0);
    free(dinv);
    free(Cb);
    free(Kb);
    free(Lr);
    free(Ur);
    free(buf);
    free(a);
    free(f0);
    return st;
}

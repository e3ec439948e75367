/* newmark.c: Newmark-beta time integration (paper Sec. 2.3).
 *
 * Per step (acceleration form), with predictors q* and v*:
 *     (M + gamma dt C + beta dt^2 K) a = f0 - C v* - K q* + sum u_i P_i
 * The matrix A0 on the left is constant and factored once. The contact
 * forces P_i enter through the contact flexibility (solve/contact.h):
 * a = z + sum_j y_j P_j with z = A0^-1 r and y_j = A0^-1 u_j.
 *
 * Only u_i^T z and the few entries u_i^T y_j are needed to find P, and u_j
 * touches five DOFs (the rail element under wheel j and the wheel), so the
 * columns of A0^-1 for those DOFs are cached (solve/colcache.h): a wheel
 * stays on one rail element for ~10 steps, and the next element shares two
 * DOFs with it. A0 is symmetric, so u_i^T z = y_i . r: z is never formed,
 * and a step costs one solve (the final a = A0^-1 (r + sum u_j P_j)) plus
 * one per newly entered DOF (~0.45 per step on the default run). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "solve/colcache.h"
#include "solve/contact.h"
#include "solve/integrator.h"

int eeh_state_bad(const double *q, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (!(fabs(q[i]) < 10.0)) return 1; /* 10 m (or rad): far beyond any physical response */
    return 0;
}

double eeh_model_omega_max(const eeh_model *m)
{
    size_t n = m->n;
    double *Mf = malloc(m->prof.nnz * sizeof *Mf), *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y);
    double lam = 0;
    if (!Mf || !x || !y) goto out;
    memcpy(Mf, m->M, m->prof.nnz * sizeof *Mf);
    for (size_t j = 0; j < n; j++) {
        double *d = eeh_sky_at(&m->prof, Mf, j, j);
        if (*d == 0) *d = 1e-12;
    }
    if (eeh_sky_factor(&m->prof, Mf)) goto out;
    for (size_t i = 0; i < n; i++) x[i] = 1.0 + 0.5 * sin(1.0 + 7.3 * (double)i);
    for (int it = 0; it < 60; it++) {
        eeh_sky_mul(&m->prof, m->K, x, y);
        eeh_sky_solve(&m->prof, Mf, y);
        double nrm = 0, dot = 0;
        for (size_t i = 0; i < n; i++) {
            nrm += y[i] * y[i];
            dot += x[i] * y[i];
        }
        double xx = 0;
        for (size_t i = 0; i < n; i++) xx += x[i] * x[i];
        lam = dot / xx;
        nrm = sqrt(nrm);
        if (!(nrm > 0)) break;
        for (size_t i = 0; i < n; i++) x[i] = y[i] / nrm;
    }
out:
    free(Mf);
    free(x);
    free(y);
    return lam > 0 ? sqrt(lam) : 0;
}

/* The predictors qs = q + dt v + cq a, vs = v + cv a, then the restoring
 * forces r = f0 - C vs - K qs row by row (Cr, Kr: C and K as rows). */
static void predict_restoring(const eeh_csr *Cr, const eeh_csr *Kr, const double *f0,
                              const double *q, const double *v, const double *a, double dt, double cq, double cv,
                              double *qs, double *vs, double *r)
{
    for (size_t i = 0; i < Kr->n; i++) {
        qs[i] = q[i] + dt * v[i] + cq * a[i];
        vs[i] = v[i] + cv * a[i];
    }
    eeh_csr_lin2(Cr, -1.0, vs, Kr, -1.0, qs, f0, r);
}

/* y_i . x = sum_l N_il (A0^-1 e_rdof) . x - (A0^-1 e_wheel) . x  (u_i as in
 * eeh_cgeom_axpy), from the wheel's cached columns. */
typedef struct wheel_cols {
    const eeh_column *c[5]; /* rail DOFs of the element (NULL where N = 0), then the wheel (NULL: none) */
} wheel_cols;

static double ydot(const eeh_cgeom *g, const wheel_cols *wc, const double *x)
{
    double s = 0;
    for (int l = 0; l < 4; l++)
        if (wc->c[l]) s += g->N[l] * eeh_column_dot(wc->c[l], x);
    if (wc->c[4]) s -= eeh_column_dot(wc->c[4], x);
    return s;
}

/* u_i^T A0^-1 u_j from the cached columns of wheel j. */
static double flex(const eeh_model *m, const eeh_cgeom *gi, size_t wi, const eeh_cgeom *gj, const wheel_cols *wc)
{
    double s = 0;
    for (int l = 0; l < 4; l++)
        if (wc->c[l]) s += gj->N[l] * eeh_cgeom_dot(m, gi, wi, wc->c[l]->v);
    if (wc->c[4]) s -= eeh_cgeom_dot(m, gi, wi, wc->c[4]->v);
    return s;
}

eeh_status eeh_newmark_run(const eeh_model *m, const double *q0, const double *v0, const double *P0,
                           const eeh_observer *obs, size_t *steps, eeh_error *err)
{
    const eeh_params *p = &m->p;
    const size_t n = m->n, nnz = m->prof.nnz;
    const int nw = m->n_wheels;
    const double dt = p->dt, beta = p->newmark_beta, gam = p->newmark_gamma;
    const double bdt2 = beta * dt * dt, gdt = gam * dt;
    const double cq = dt * dt * (0.5 - beta), cv = dt * (1.0 - gam);
    *steps = 0;

    /* conditional stability (beta < gamma / 2): dt <= Omega_crit / w_max */
    if (beta < 0.5 * gam - 1e-12) {
        double wmax = eeh_model_omega_max(m);
        double om = 1.0 / sqrt(0.5 * gam - beta);
        if (wmax * dt > om)
            return eeh_fail(err, EEH_E_INPUT,
                            "key 'solver.dt' = %g s: too large for Newmark beta = %g, gamma = %g; allowed <= %.3g s "
                            "(w_max = %.4g rad/s), or use solver.beta = 0.25",
                            dt, beta, gam, om / wmax, wmax);
    }

    double *A = malloc(nnz * sizeof *A), *dinv = malloc(n * sizeof *dinv);
    double *q = malloc(n * sizeof *q), *v = calloc(n, sizeof *v), *a = calloc(n, sizeof *a);
    double *qs = malloc(n * sizeof *qs), *vs = malloc(n * sizeof *vs), *r = malloc(n * sizeof *r);
    /* 40 columns: the 20 of four wheels in use, and the ones they just left */
    eeh_colcache cc;
    int cc_ok = eeh_colcache_init(&cc, &m->prof, 40) == 0;
    eeh_csr Cr, Kr;
    int cr_ok = eeh_csr_from_sky(&Cr, &m->prof, m->C) == 0, kr_ok = eeh_csr_from_sky(&Kr, &m->prof, m->K) == 0;
    eeh_status st = EEH_OK;
    if (!A || !dinv || !q || !v || !a || !qs || !vs || !r || !cc_ok || !cr_ok || !kr_ok) {
        st = eeh_fail(err, EEH_E_NOMEM, "out of memory");
        goto done;
    }
    for (size_t i = 0; i < nnz; i++) A[i] = m->M[i] + gam * dt * m->C[i] + bdt2 * m->K[i];
    size_t bad = eeh_sky_factor_inv(&m->prof, A, dinv);
    if (bad) {
        st = eeh_fail(err, EEH_E_SOLVER, "Newmark: singular effective matrix at DOF %zu", bad - 1);
        goto done;
    }
    eeh_colcache_reset(&cc, A, dinv);
    memcpy(q, q0, n * sizeof *q);
    if (v0) memcpy(v, v0, n * sizeof *v);
    double P[4] = {0}, kt[4] = {0};
    for (int i = 0; i < nw; i++) P[i] = P0[i];
    eeh_cgeom g[4];
    eeh_model_contacts(m, 0.0, g);
    /* start: static equilibrium, carried along (v0) or at rest; a = 0 */
    if (obs->sample(obs->ctx, 0.0, q, v, a, P, g)) goto done;

    size_t nsteps;
    if (eeh_step_count(m->t_end, dt, &nsteps) != 0) {
        st = eeh_fail(err, EEH_E_INPUT, "run of %g s at solver.dt = %g s: more than %g steps", m->t_end, dt,
                      EEH_MAX_STEPS);
        goto done;
    }
    for (size_t s = 1; s <= nsteps; s++) {
        double t = (double)s * dt;
        predict_restoring(&Cr, &Kr, m->f0, q, v, a, dt, cq, cv, qs, vs, r);
        if (m->force) m->force(m->force_ctx, t, r);
        eeh_model_contacts(m, t, g);
        /* the contact flexibility from cached columns of A0^-1; with A0
         * symmetric, u_i^T A0^-1 r = (A0^-1 u_i) . r, so the free
         * acceleration z = A0^-1 r is never formed: one solve per step */
        wheel_cols wc[4];
        for (int j = 0; j < nw; j++) {
            for (int l = 0; l < 4; l++) wc[j].c[l] = g[j].N[l] != 0.0 ? eeh_colcache_get(&cc, g[j].rdof[l]) : NULL;
            wc[j].c[4] = m->wheel[j].dof != EEH_NONE ? eeh_colcache_get(&cc, m->wheel[j].dof) : NULL;
        }
        double ub[4], F[16];
        for (int i = 0; i < nw; i++) {
            size_t wd = m->wheel[i].dof;
            ub[i] = eeh_cgeom_dot(m, &g[i], wd, qs) + bdt2 * ydot(&g[i], &wc[i], r);
            for (int j = 0; j < nw; j++) F[i * nw + j] = bdt2 * flex(m, &g[i], wd, &g[j], &wc[j]);
        }
        if (eeh_contact_solve(m, g, ub, F, P, kt) != 0) {
            st = eeh_fail(err, EEH_E_DIVERGED, "wheel-rail contact iteration failed at t = %.6g s", t);
            goto done;
        }
        /* a = A0^-1 (r + sum_j u_j P_j), then the correctors */
        for (int j = 0; j < nw; j++) eeh_cgeom_axpy(&g[j], m->wheel[j].dof, P[j], r);
        eeh_sky_solve_inv(&m->prof, A, dinv, r);
        double *tmp = a;
        a = r;
        r = tmp;
        int blown = 0;
        for (size_t i = 0; i < n; i++) {
            double qi = qs[i] + bdt2 * a[i];
            q[i] = qi;
            v[i] = vs[i] + gdt * a[i];
            blown |= !(fabs(qi) < 10.0); /* as eeh_state_bad */
        }
        *steps = s;
        if (blown) {
            st = eeh_fail(err, EEH_E_DIVERGED, "simulation diverged at t = %.6g s (dt = %g s)", t, dt);
            goto done;
        }
        if (obs->sample(obs->ctx, t, q, v, a, P, g)) goto done;
    }
done:
    free(A);
    free(dinv);
    free(q);
    free(v);
    free(a);
    free(qs);
    free(vs);
    free(r);
    if (cc_ok) eeh_colcache_free(&cc);
    if (cr_ok) eeh_csr_free(&Cr);
    if (kr_ok) eeh_csr_free(&Kr);
    return st;
}

/* newmark.c: Newmark-beta time integration (paper Sec. 2.3).
 *
 * Per step (acceleration form), with predictors q* and v*:
 *     (M + gamma dt C + beta dt^2 K) a = f0 - C v* - K q* + sum u_i P_i
 * The matrix A0 on the left is constant and factored once. The contact
 * forces P_i enter through the contact flexibility (solve/contact.h):
 * a = z + sum_j y_j P_j with z = A0^-1 r and y_j = A0^-1 u_j.
 *
 * Only the few entries u_i^T y_j are needed to find P, and u_j touches five
 * DOFs (the rail element under wheel j and the wheel), so the columns of
 * A0^-1 for those DOFs are cached: a wheel stays on one rail element for
 * ~10 steps, and the next element shares two DOFs with it. A step then
 * costs two solves (z, and the final a = A0^-1 (r + sum u_j P_j)) plus one
 * solve per newly entered DOF. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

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

/* Columns of A0^-1 for the DOFs under the wheels, least recently used out. */
#define COLS 40
typedef struct colcache {
    size_t n;
    size_t tag[COLS];
    unsigned long used[COLS];
    unsigned long clock;
    double *col; /* COLS x n */
} colcache;

static const double *column(colcache *cc, const eeh_profile *pr, const double *A, size_t d)
{
    int lru = 0;
    for (int k = 0; k < COLS; k++) {
        if (cc->tag[k] == d) {
            cc->used[k] = ++cc->clock;
            return cc->col + (size_t)k * cc->n;
        }
        if (cc->used[k] < cc->used[lru]) lru = k;
    }
    double *c = cc->col + (size_t)lru * cc->n;
    memset(c, 0, cc->n * sizeof *c);
    c[d] = 1.0;
    eeh_sky_solve(pr, A, c);
    cc->tag[lru] = d;
    cc->used[lru] = ++cc->clock;
    return c;
}

/* u_i^T A0^-1 u_j from cached columns. */
static double flex(colcache *cc, const eeh_model *m, const double *A, const eeh_cgeom *gi, size_t wi,
                   const eeh_cgeom *gj, size_t wj)
{
    double s = 0;
    for (int l = 0; l < 4; l++)
        if (gj->N[l] != 0.0) s += gj->N[l] * eeh_cgeom_dot(m, gi, wi, column(cc, &m->prof, A, gj->rdof[l]));
    if (wj != EEH_NONE) s -= eeh_cgeom_dot(m, gi, wi, column(cc, &m->prof, A, wj));
    return s;
}

eeh_status eeh_newmark_run(const eeh_model *m, const double *q0, const double *v0, const double *P0,
                           const eeh_observer *obs, size_t *steps, eeh_error *err)
{
    const eeh_params *p = &m->p;
    const size_t n = m->n, nnz = m->prof.nnz;
    const int nw = m->n_wheels;
    const double dt = p->dt, beta = p->newmark_beta, gam = p->newmark_gamma;
    const double bdt2 = beta * dt * dt;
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

    double *A = malloc(nnz * sizeof *A);
    double *q = malloc(n * sizeof *q), *v = calloc(n, sizeof *v), *a = calloc(n, sizeof *a);
    double *qs = malloc(n * sizeof *qs), *vs = malloc(n * sizeof *vs), *r = malloc(n * sizeof *r);
    colcache cc = {.n = n, .clock = 1};
    cc.col = malloc(COLS * n * sizeof *cc.col);
    for (int k = 0; k < COLS; k++) {
        cc.tag[k] = EEH_NONE;
        cc.used[k] = 0;
    }
    double *z = malloc(n * sizeof *z);
    eeh_status st = EEH_OK;
    if (!A || !q || !v || !a || !qs || !vs || !r || !cc.col || !z) {
        st = eeh_fail(err, EEH_E_NOMEM, "out of memory");
        goto done;
    }
    for (size_t i = 0; i < nnz; i++) A[i] = m->M[i] + gam * dt * m->C[i] + bdt2 * m->K[i];
    size_t bad = eeh_sky_factor(&m->prof, A);
    if (bad) {
        st = eeh_fail(err, EEH_E_SOLVER, "Newmark: singular effective matrix at DOF %zu", bad - 1);
        goto done;
    }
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
        for (size_t i = 0; i < n; i++) {
            qs[i] = q[i] + dt * v[i] + dt * dt * (0.5 - beta) * a[i];
            vs[i] = v[i] + dt * (1.0 - gam) * a[i];
        }
        memcpy(r, m->f0, n * sizeof *r);
        eeh_sky_sub2(&m->prof, m->C, vs, m->K, qs, r);
        if (m->force) m->force(m->force_ctx, t, r);
        memcpy(z, r, n * sizeof *z);
        eeh_sky_solve(&m->prof, A, z);
        eeh_model_contacts(m, t, g);
        double ub[4], F[16];
        for (int i = 0; i < nw; i++) {
            size_t wd = m->wheel[i].dof;
            ub[i] = eeh_cgeom_dot(m, &g[i], wd, qs) + bdt2 * eeh_cgeom_dot(m, &g[i], wd, z);
            for (int j = 0; j < nw; j++) F[i * nw + j] = bdt2 * flex(&cc, m, A, &g[i], wd, &g[j], m->wheel[j].dof);
        }
        if (eeh_contact_solve(m, g, ub, F, P, kt) != 0) {
            st = eeh_fail(err, EEH_E_DIVERGED, "wheel-rail contact iteration failed at t = %.6g s", t);
            goto done;
        }
        /* a = A0^-1 (r + sum_j u_j P_j) */
        for (int j = 0; j < nw; j++) eeh_cgeom_axpy(&g[j], m->wheel[j].dof, P[j], r);
        eeh_sky_solve(&m->prof, A, r);
        for (size_t i = 0; i < n; i++) {
            a[i] = r[i];
            q[i] = qs[i] + bdt2 * a[i];
            v[i] = vs[i] + gam * dt * a[i];
        }
        *steps = s;
        if (eeh_state_bad(q, n)) {
            st = eeh_fail(err, EEH_E_DIVERGED, "simulation diverged at t = %.6g s (dt = %g s)", t, dt);
            goto done;
        }
        if (obs->sample(obs->ctx, t, q, v, a, P, g)) goto done;
    }
done:
    free(A);
    free(q);
    free(v);
    free(a);
    free(qs);
    free(vs);
    free(r);
    free(z);
    free(cc.col);
    return st;
}

/* static.c: static equilibrium of the coupled system at t = 0.
 *
 * The vehicle floats on its suspension and only the contacts hold it up, so
 * K alone is singular: the static matrix K + sum k_i u_i u_i^T couples each
 * wheel DOF to the rail under it. The vehicle DOFs are numbered last, so
 * extending the wheel columns' profile up to the rail DOFs they touch keeps
 * the skyline factorisation cheap (a few tall columns). Newton on q handles
 * the nonlinear Hertz law and loss of contact.
 *
 * Convergence is judged on the residual, scaled to the problem: the
 * componentwise relative residual (backward error)
 *     omega = max_i |r_i| / (|f0| + |K| |q| + sum_w |u_w| (|P_w| + k_w |u_w|^T |q|))_i
 * says to what relative precision every equation balances the forces that
 * meet in it, whatever the units of the DOF or the stiffness of its
 * element. Its rounding floor is a few machine epsilons for any mesh (LDL^T
 * is backward stable), so the tolerance STATIC_OMEGA = 1e-11 leaves a
 * factor of ~1e4 above it. The former test, an absolute Newton increment
 * of 1e-13 x max|q|, sat below the rounding floor of the increment once
 * the rail elements got short (element stiffness ~ EI/h^3): at
 * track.elements_per_bay >= 31 the increment stalled at ~3e-13 x max|q|
 * and every run failed (tests/model/test_static.c runs every allowed
 * value).
 *
 * An equation whose own magnitudes are all at the underflow level has no
 * relative precision to speak of: along a long rail (eeh.count = 8 at
 * eeh.pitch = 100 m, ~700 m of rail) the bowl under the wheels decays as
 * e^{-beta x} (beta ~ 1.3 /m) to below 1e-308 m, q and K q there are
 * subnormal numbers or 0, r_i and its scale are the same subnormal and
 * omega stuck at exactly 1 whatever Newton did (issue 20, item 12). As in
 * Arioli, Demmel & Duff (1989), "Solving sparse linear systems with sparse
 * backward error", SIAM J. Matrix Anal. Appl. 10(2), 165-190, the scale of
 * every equation gets the floor n eps (|K| 1)_i max|q|: the size of the
 * rounding in a product of row i with any q of the solution's magnitude.
 * Where the local terms are larger (near the wheels) the floor changes
 * omega by less than n eps relatively; where they vanish the floor is the
 * physical scale, ~1e-7 N for the defaults. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "model/model.h"

#define STATIC_OMEGA 1e-11 /* componentwise relative residual accepted (see above) */
#define STATIC_MAXIT 60    /* Newton iterations; quadratic convergence needs < 10 */

/* y = |A| |x| for a symmetric skyline matrix (both triangles). */
static void abs_mul(const eeh_profile *pr, const double *a, const double *x, double *y)
{
    memset(y, 0, pr->n * sizeof *y);
    for (size_t j = 0; j < pr->n; j++) {
        const double *col = a + pr->ptr[j] - pr->first[j];
        for (size_t i = pr->first[j]; i < j; i++) {
            y[i] += fabs(col[i]) * fabs(x[j]);
            y[j] += fabs(col[i]) * fabs(x[i]);
        }
        y[j] += fabs(col[j]) * fabs(x[j]);
    }
}

/* y += |s| |u| */
static void abs_axpy(const eeh_cgeom *g, size_t wheel_dof, double s, double *y)
{
    for (int k = 0; k < 4; k++) y[g->rdof[k]] += fabs(s * g->N[k]);
    if (wheel_dof != EEH_NONE) y[wheel_dof] += fabs(s);
}

eeh_status eeh_model_static_at(const eeh_model *m, double t, double *q, double *P, eeh_error *err)
{
    const size_t n = m->n;
    const size_t nw = m->n_wheels > 0 ? (size_t)m->n_wheels : 1;
    eeh_cgeom *g = malloc(nw * sizeof *g);
    double *kt = malloc(nw * sizeof *kt);
    size_t *first = malloc(n * sizeof *first);
    if (!g || !kt || !first) {
        free(g);
        free(kt);
        free(first);
        return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    }
    eeh_model_contacts(m, t, g);
    memcpy(first, m->prof.first, n * sizeof *first);
    for (int i = 0; i < m->n_wheels; i++) {
        size_t w = m->wheel[i].dof;
        if (w == EEH_NONE) continue;
        for (int k = 0; k < 4; k++)
            if (g[i].rdof[k] < first[w]) first[w] = g[i].rdof[k];
    }
    /* columns after a wheel column need no change: the profile of column j
     * only has to cover its own nonzeros */
    eeh_profile pr;
    if (eeh_profile_init(&pr, n, first) != 0) {
        free(g);
        free(kt);
        free(first);
        return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    }
    free(first);
    double *A = malloc(pr.nnz * sizeof *A), *r = malloc(n * sizeof *r), *Kq = malloc(n * sizeof *Kq);
    double *sc = malloc(n * sizeof *sc), *krow = malloc(n * sizeof *krow);
    eeh_status st = EEH_OK;
    if (!A || !r || !Kq || !sc || !krow) {
        st = eeh_fail(err, EEH_E_NOMEM, "out of memory");
        goto done;
    }
    for (size_t j = 0; j < n; j++) Kq[j] = 1.0;
    abs_mul(&m->prof, m->K, Kq, krow); /* (|K| 1)_i, for the floor of the scale (above) */
    memset(q, 0, n * sizeof *q);
    for (int i = 0; i < m->n_wheels; i++) {
        P[i] = m->wheel[i].dof == EEH_NONE ? m->wheel[i].load : m->P0;
        kt[i] = eeh_contact_tangent0(m);
    }
    double omega = INFINITY;
    for (int it = 0;; it++) {
        /* residual r = f0 + sum u_i P_i(q) - K q, tangent A = K + sum k_i u u^T;
         * sc = |f0| + |K| |q| + sum |u_i| (|P_i| + k_i (|u_i|^T |q| + |r_i|)), the
         * scale of each equation: the sum of the magnitudes that meet in it */
        eeh_sky_mul(&m->prof, m->K, q, Kq);
        for (size_t j = 0; j < n; j++) r[j] = m->f0[j] - Kq[j];
        abs_mul(&m->prof, m->K, q, sc);
        for (size_t j = 0; j < n; j++) sc[j] += fabs(m->f0[j]);
        memset(A, 0, pr.nnz * sizeof *A);
        for (size_t j = 0; j < n; j++)
            for (size_t i = m->prof.first[j]; i <= j; i++)
                *eeh_sky_at(&pr, A, i, j) = m->K[m->prof.ptr[j] + (i - m->prof.first[j])];
        for (int w = 0; w < m->n_wheels; w++) {
            size_t wd = m->wheel[w].dof;
            if (wd != EEH_NONE && it > 0) {
                P[w] = eeh_wheel_force(m, w, &g[w], q, &kt[w]);
                if (kt[w] == 0) kt[w] = m->kh * 1e-6; /* keep the wheel attached while iterating */
            }
            eeh_cgeom_axpy(&g[w], wd, P[w], r);
            if (wd == EEH_NONE) {
                abs_axpy(&g[w], wd, P[w], sc);
                continue;
            }
            /* P = law(-u^T q - r): its rounding scale is kt (|u|^T |q| + |r|) */
            double uq = fabs(q[wd]) + fabs(g[w].r);
            for (int k = 0; k < 4; k++) uq += fabs(g[w].N[k] * q[g[w].rdof[k]]);
            abs_axpy(&g[w], wd, fabs(P[w]) + kt[w] * uq, sc);
            /* it == 0: linearised start, P = kt d with d measured from q = 0 */
            if (it == 0) eeh_cgeom_axpy(&g[w], wd, -P[w], r);
            size_t d[5] = {g[w].rdof[0], g[w].rdof[1], g[w].rdof[2], g[w].rdof[3], wd};
            double c[5] = {g[w].N[0], g[w].N[1], g[w].N[2], g[w].N[3], -1.0};
            for (int a = 0; a < 5; a++)
                for (int b = 0; b < 5; b++)
                    if (d[a] <= d[b]) *eeh_sky_at(&pr, A, d[a], d[b]) += kt[w] * c[a] * c[b];
        }
        if (it > 0) {
            double qmax = 0;
            for (size_t j = 0; j < n; j++)
                if (fabs(q[j]) > qmax) qmax = fabs(q[j]);
            const double floor_c = (double)n * DBL_EPSILON * qmax;
            omega = 0;
            for (size_t j = 0; j < n; j++) {
                /* sc >= |r|: terms of r; the floor (above) for equations at the underflow level */
                double w = r[j] == 0.0 ? 0.0 : fabs(r[j]) / (sc[j] + floor_c * krow[j]);
                if (!(w <= omega)) omega = w;
            }
            if (omega <= STATIC_OMEGA) break;
            if (it == STATIC_MAXIT) {
                st = eeh_fail(err, EEH_E_SOLVER,
                              "static solve did not converge: relative residual %.3g after %d Newton iterations "
                              "(tolerance %g)",
                              omega, STATIC_MAXIT, STATIC_OMEGA);
                goto done;
            }
        }
        /* DOFs without stiffness (the circuit charge) stay at zero */
        for (size_t j = 0; j < n; j++) {
            double *djj = eeh_sky_at(&pr, A, j, j);
            if (*djj == 0.0) *djj = 1.0;
        }
        if (it == 0) {
            /* linear start: A q = f0 - sum u k r */
            for (size_t j = 0; j < n; j++) r[j] = m->f0[j];
            for (int w = 0; w < m->n_wheels; w++) {
                size_t wd = m->wheel[w].dof;
                if (wd == EEH_NONE)
                    eeh_cgeom_axpy(&g[w], wd, P[w], r);
                else
                    eeh_cgeom_axpy(&g[w], wd, -kt[w] * g[w].r, r);
            }
        }
        size_t bad = eeh_sky_factor(&pr, A);
        if (bad) {
            st = eeh_fail(err, EEH_E_SOLVER, "static solve: singular stiffness at DOF %zu", bad - 1);
            goto done;
        }
        eeh_sky_solve(&pr, A, r);
        double qmax = 0;
        for (size_t j = 0; j < n; j++) {
            if (it == 0)
                q[j] = r[j];
            else
                q[j] += r[j];
            if (fabs(q[j]) > qmax) qmax = fabs(q[j]);
        }
        if (!isfinite(qmax)) {
            st = eeh_fail(err, EEH_E_DIVERGED, "static solve diverged");
            goto done;
        }
    }
    for (int w = 0; w < m->n_wheels; w++) {
        if (m->wheel[w].dof != EEH_NONE) P[w] = eeh_wheel_force(m, w, &g[w], q, &kt[w]);
    }
done:
    free(g);
    free(kt);
    free(A);
    free(r);
    free(Kq);
    free(sc);
    free(krow);
    eeh_profile_free(&pr);
    return st;
}

eeh_status eeh_model_static(const eeh_model *m, double *q, double *P, eeh_error *err)
{
    return eeh_model_static_at(m, 0.0, q, P, err);
}

/* The start state: the static equilibrium at t = 0, carried along with the
 * vehicle. A vehicle moving at speed V over the track carries its static
 * deflection bowl with it, q(t) ~ q_s(x_front(t)), so the consistent
 * initial velocity is v0 = V dq_s/dx, here a central difference of two more
 * static solves a tenth of the shortest element's crossing time apart. It
 * covers every DOF (rail, supports, lever, and the vehicle following the
 * irregularity). Starting from rest instead (v0 = 0) leaves the moving bowl
 * to build up dynamically and rings the rail's undamped high modes:
 * measured on the default problem, Newmark and CVODE then differed by
 * 0.996 % of the static wheel load at t = 1.3 ms (this start: 0.21 %) and
 * the window's rail acceleration rms depended on observe.run_in (5.09,
 * 4.95, 4.69 m/s^2 for 6, 15, 30 m; this start: 4.52, 4.52, 4.51). */
eeh_status eeh_model_start(const eeh_model *m, double *q0, double *v0, double *P0, eeh_error *err)
{
    const size_t n = m->n;
    eeh_status st = eeh_model_static_at(m, 0.0, q0, P0, err);
    if (st != EEH_OK) return st;
    memset(v0, 0, n * sizeof *v0);
    if (!(m->speed > 0)) return EEH_OK;
    double h = INFINITY;
    for (size_t i = 1; i < m->n_nodes; i++)
        if (m->node_x[i] - m->node_x[i - 1] < h) h = m->node_x[i] - m->node_x[i - 1];
    double tau = 0.1 * h / m->speed;
    double *qm = malloc(n * sizeof *qm), *Ps = malloc((m->n_wheels > 0 ? (size_t)m->n_wheels : 1) * sizeof *Ps);
    if (!qm || !Ps) {
        free(qm);
        free(Ps);
        return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    }
    st = eeh_model_static_at(m, tau, v0, Ps, err);
    if (st == EEH_OK) st = eeh_model_static_at(m, -tau, qm, Ps, err);
    if (st == EEH_OK)
        for (size_t i = 0; i < n; i++) v0[i] = (v0[i] - qm[i]) / (2 * tau);
    free(qm);
    free(Ps);
    return st;
}

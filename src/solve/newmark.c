/* newmark.c: Newmark-beta time integration (paper Sec. 2.3).
 *
 * Per step (acceleration form), with predictors q* and v*:
 *     (M + gamma dt C + beta dt^2 K) a = f0 - C v* - K q* + sum u_i P_i
 * The matrix A0 on the left is constant and factored once. The contact
 * forces P_i enter through the contact flexibility (model/contact.h):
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

#include "model/lever.h"
#include "solve/colcache.h"
#include "solve/flex.h"
#include "solve/integrator.h"
#include "solve/rowpair.h"
#include "solve/window.h"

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
 * forces r = f0 - C vs - K qs row by row (CK: C and K as rows of one pattern). */
static void predict_restoring(const eeh_rowpair *CK, const double *f0, const double *q, const double *v,
                              const double *a, double dt, double cq, double cv, double *qs, double *vs, double *r)
{
    for (size_t i = 0; i < CK->n; i++) {
        qs[i] = q[i] + dt * v[i] + cq * a[i];
        vs[i] = v[i] + cv * a[i];
    }
    eeh_rowpair_lin2(CK, -1.0, vs, -1.0, qs, f0, r);
}

/* The system a step solves: the whole model, or the sliding window's
 * (solve/window.h), with its factor, rows and column cache. */
typedef struct nm_sys {
    size_t n;
    const eeh_profile *pr;
    const double *f0;
    double *A, *dinv;
    eeh_rowpair CK; /* C and K */
    eeh_colcache cc;
    int ck_ok, cc_ok;
} nm_sys;

static void sys_free(nm_sys *y)
{
    free(y->A);
    free(y->dinv);
    if (y->ck_ok) eeh_rowpair_free(&y->CK);
    if (y->cc_ok) eeh_colcache_free(&y->cc);
    memset(y, 0, sizeof *y);
}

/* A = M + gamma dt C + beta dt^2 K factored, the rows of C and K, an empty
 * column cache: EEH_OK, or an error (out of memory, singular A). Called
 * again on each move of a sliding window: the column cache keeps its
 * storage (eeh_colcache_rebind; a fresh 320-column cache of an 8-car
 * window is 10 MB to allocate and zero). */
static eeh_status sys_build(nm_sys *y, const eeh_profile *pr, const double *M, const double *C, const double *K,
                            const double *f0, double gdt, double bdt2, const size_t *dof, size_t cols,
                            eeh_error *err)
{
    free(y->A);
    free(y->dinv);
    if (y->ck_ok) eeh_rowpair_free(&y->CK);
    y->n = pr->n;
    y->pr = pr;
    y->f0 = f0;
    y->A = malloc((pr->nnz ? pr->nnz : 1) * sizeof *y->A);
    y->dinv = malloc((pr->n ? pr->n : 1) * sizeof *y->dinv);
    y->ck_ok = eeh_rowpair_from_sky(&y->CK, pr, C, K) == 0;
    y->cc_ok = y->cc_ok ? eeh_colcache_rebind(&y->cc, pr) == 0 : eeh_colcache_init(&y->cc, pr, cols) == 0;
    if (!y->A || !y->dinv || !y->ck_ok || !y->cc_ok) return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    for (size_t i = 0; i < pr->nnz; i++) y->A[i] = M[i] + gdt * C[i] + bdt2 * K[i];
    size_t bad = eeh_sky_factor_inv(pr, y->A, y->dinv);
    if (bad)
        return eeh_fail(err, EEH_E_SOLVER, "Newmark: singular effective matrix at DOF %zu", dof ? dof[bad - 1] : bad - 1);
    eeh_colcache_reset(&y->cc, y->A, y->dinv);
    return EEH_OK;
}

/* ---- end stops (harvester.stroke_limit; model/lever.h eeh_stop_force) ----
 *
 * Stop k acts with a force S_k along u_k = e_tip - e_coil (the coil's DOF
 * left out when it is ground or prescribed: then its motion is an offset).
 * Like the wheel contacts it enters the step through the flexibility: with
 * y_k = A0^-1 u_k (one solve per factorisation),
 *     d_k  = u_k^T q_{n+1} = u_k^T qs + beta dt^2 (y_k . r' + sum_l (u_k . y_l) S_l)
 *     d_k' = u_k^T v_{n+1} = u_k^T vs + gamma dt (the same bracket)
 * with r' the right-hand side with the contact forces. The law S =
 * F(d, d') is piecewise linear, so each stop's S_k given the others is
 * solved exactly (stop_solve); stops and contacts are iterated in turn
 * (block Gauss-Seidel: the contacts' ub gets beta dt^2 (u_i . y_k) S_k)
 * until no S_k changes by more than 1e-9 of the largest (at most
 * STOP_ITER rounds). A step with every stop open takes the one contact
 * solve of a run without stops and adds nothing: results bit for bit those
 * without stops. The diode bridge (harvester.circuit = bridge) is the same
 * kind of element on the circuit charge's row (u = e_charge, S the bridge
 * voltage; bridge_solve below), iterated with the stops and contacts. */
#define STOP_ITER 200

typedef struct nm_stop {
    int bridge;        /* 0: an end stop on the far end; 1: the diode bridge on the circuit charge's row */
    int harv;          /* which lever EEH (attachment order): the observer's store_v index */
    size_t tip, coil;  /* model DOFs; coil EEH_NONE = ground or prescribed (m->coil_motion); bridge: tip = charge */
    size_t ts, cs;     /* the same in the stepped system (EEH_NONE outside it) */
    double *y;         /* A0^-1 u (stepped system) */
    double S;          /* N on the tip (stop), V on the flipped charge row (bridge: the bridge voltage) */
    double I;          /* A, bridge: the coil current of the step */
    double V;          /* V, bridge: the storage voltage (capacitor state, or the battery's) */
} nm_stop;

/* the nonlinear elements of the model: per EEH with them (its kind's
 * features, model/attach.h) an end stop (harvester.stroke_limit) and a
 * bridge (harvester.circuit = bridge) */
static size_t stops_list(const eeh_model *m, nm_stop *st, size_t max)
{
    size_t n = 0;
    const eeh_params *p = &m->p;
    if (eeh_lever_is_linear(p)) return 0;
    int h = 0;
    for (size_t i = 0; i < m->n_att; i++) {
        const eeh_attachment *at = &m->att[i];
        unsigned f = at->ops->features ? at->ops->features(p) : 0;
        if (!(f & (EEH_ATT_STOPS | EEH_ATT_BRIDGE))) continue;
        if ((f & EEH_ATT_STOPS) && n < max)
            st[n++] = (nm_stop){.harv = h, .tip = at->tip_dof, .coil = m->coil_motion ? EEH_NONE : at->base_dof};
        if ((f & EEH_ATT_BRIDGE) && at->charge_dof != EEH_NONE && n < max)
            st[n++] = (nm_stop){.bridge = 1, .harv = h, .tip = at->charge_dof, .coil = EEH_NONE,
                                .V = p->storage == EEH_STORE_BATTERY ? p->store_V : p->store_V0};
        h++;
    }
    return n;
}

static double u_dot(const nm_stop *k, const double *x) { return x[k->ts] - (k->cs == EEH_NONE ? 0.0 : x[k->cs]); }

/* y_k = A0^-1 u_k of every stop in the stepped system (map: model DOF ->
 * stepped, NULL = the same); a stop outside the window is left open */
static void stops_bind(nm_stop *st, size_t ns, const nm_sys *y, const long *map)
{
    for (size_t k = 0; k < ns; k++) {
        nm_stop *s = &st[k];
        s->ts = map ? (map[s->tip] < 0 ? EEH_NONE : (size_t)map[s->tip]) : s->tip;
        s->cs = s->coil == EEH_NONE ? EEH_NONE : map ? (map[s->coil] < 0 ? EEH_NONE : (size_t)map[s->coil]) : s->coil;
        if (s->ts == EEH_NONE) continue;
        memset(s->y, 0, y->n * sizeof *s->y);
        s->y[s->ts] = 1.0;
        if (s->cs != EEH_NONE) s->y[s->cs] = -1.0;
        eeh_sky_solve_inv(y->pr, y->A, y->dinv, s->y);
    }
}

/* The force S of one stop with d = d0 + b S, d' = e0 + c S (b = beta dt^2
 * u.y, c = gamma dt u.y > 0): the law's fixed point, exact for the
 * piecewise-linear law (the damping's jump at contact: d = +-g held). */
static double stop_solve(const eeh_params *p, double d0, double e0, double b, double c)
{
    double g = p->stroke_limit, k = p->stop_k, cs = p->stop_c;
    if (fabs(d0) <= g) return 0.0;
    double sg = d0 > g ? 1.0 : -1.0;                 /* which stop */
    double S = -(k * (d0 - sg * g) + cs * e0) / (1.0 + k * b + cs * c);
    if (S * sg > 0) return 0.0;                      /* separating: the law never pulls */
    if ((d0 + b * S - sg * g) * sg < 0) S = (sg * g - d0) / b; /* pushed back past the limit: held at it */
    return S;
}

/* The bridge on the flipped charge row (model/lever.c: -L I' - R_i I +
 * B l v_rel = u_b): with the step's current I = e0 + c S (c = gamma dt
 * e_c.A0^-1 e_c < 0 on the quasi-definite system, kappa = -c), the bridge
 * voltage is u_b(I) = sign(I) (V0 + R_s |I| + 2 V_d(|I|)) while it
 * conducts and anything in [-(V0 + 2 V_d(0+)), +] while it blocks (I = 0,
 * both diode pairs reverse-biased). The storage enters as V0 + R_s |I|:
 * a battery V_b with its internal resistance, or the capacitor's backward
 * Euler step V_{n+1} = (V_n + dt |I| / C) / (1 + dt / (R_leak C)), so the
 * step is implicit in the diodes and the storage. V_d = V_f, or Shockley
 * n V_T ln(1 + |I| / I_s) (no blocking band: Newton from the left on the
 * increasing concave residual, monotone). Returns S = u_b; *I the current. */
#define EEH_VT 0.025852 /* V, thermal voltage k T / q at 300 K */
static double bridge_solve(const eeh_params *p, double V0, double Rs, double e0, double c, double *I)
{
    double kap = -c, sh = p->diode_is > 0, nvt = p->diode_n * EEH_VT;
    double band = kap * (V0 + (sh ? 0.0 : 2.0 * p->diode_vf));
    if (!(kap > 0) || fabs(e0) <= band) {
        *I = 0.0;
        return kap > 0 ? e0 / kap : 0.0;
    }
    double sg = e0 > 0 ? 1.0 : -1.0, a = fabs(e0), x;
    if (!sh) {
        x = (a - band) / (1.0 + kap * Rs);
    } else {
        /* g(x) = x (1 + kap Rs) + 2 kap n V_T ln(1 + x / I_s) - (a - kap V0) */
        double rhs = a - kap * V0, k1 = 1.0 + kap * Rs;
        x = 0.0;
        for (int it = 0; it < 200; it++) {
            double gx = x * k1 + 2 * kap * nvt * log1p(x / p->diode_is) - rhs;
            double dg = k1 + 2 * kap * nvt / (p->diode_is + x);
            double dx = -gx / dg;
            x += dx;
            if (fabs(dx) <= 1e-15 * x) break;
        }
    }
    *I = sg * x;
    double vd = sh ? nvt * log1p(x / p->diode_is) : p->diode_vf;
    return sg * (V0 + Rs * x + 2.0 * vd);
}

/* The storage behind bridge k over a step of dt: V0 and R_s of the law */
static void storage_law(const eeh_params *p, double V, double dt, double *V0, double *Rs)
{
    if (p->storage == EEH_STORE_BATTERY) {
        *V0 = p->store_V;
        *Rs = p->store_R;
        return;
    }
    double den = 1.0 + dt / (p->store_R_leak * p->store_C);
    *V0 = V / den;
    *Rs = dt / p->store_C / den;
}

eeh_status eeh_newmark_run(const eeh_model *m, const double *q0, const double *v0, const double *P0,
                           const eeh_observer *obs, size_t *steps, eeh_error *err)
{
    const eeh_params *p = &m->p;
    const size_t n = m->n;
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

    /* full state (what the observer sees) and the stepped one: the same
     * arrays without a window, the window's DOFs (gathered) with one */
    /* cached columns: the 5 of each wheel in use and the 5 it just left (40
     * for one car; a train's wheels need theirs all at once) */
    const size_t cols = nw > 4 ? 10 * (size_t)nw : 40;
    const int per_car = eeh_flex_per_car(m); /* wheels of one car */
    const int slide = eeh_window_applies(m);
    eeh_window win;
    int win_ok = slide ? eeh_window_init(&win, m) == 0 : 0;
    nm_sys sy = {0};
    double *qf = malloc(n * sizeof *qf), *vf = calloc(n, sizeof *vf), *af = calloc(n, sizeof *af);
    double *q = slide ? malloc(n * sizeof *q) : qf, *v = slide ? calloc(n, sizeof *v) : vf;
    double *a = slide ? calloc(n, sizeof *a) : af;
    double *qs = malloc(n * sizeof *qs), *vs = malloc(n * sizeof *vs), *r = malloc(n * sizeof *r);
    /* per wheel: forces, tangents, geometry (model and stepped DOFs), wheel
     * DOFs, cached columns, u_i^T q_b, the flexibility, the Newton scratch */
    const size_t nw1 = nw > 0 ? (size_t)nw : 1;
    double *P = calloc(nw1, sizeof *P), *kt = calloc(nw1, sizeof *kt), *ub = malloc(nw1 * sizeof *ub);
    double *F = malloc(nw1 * nw1 * sizeof *F), *cw = malloc((eeh_contact_work_size(nw) + 1) * sizeof *cw);
    eeh_cgeom *g = malloc(nw1 * sizeof *g), *gc = malloc(nw1 * sizeof *gc);
    size_t *wd = malloc(nw1 * sizeof *wd);
    int *band = malloc(2 * nw1 * sizeof *band);
    eeh_wheel_cols *wc = malloc(nw1 * sizeof *wc);
    nm_stop stops[EEH_MAX_EEH];
    const size_t nst = stops_list(m, stops, EEH_MAX_EEH);
    double *ys = nst ? calloc(nst * n, sizeof *ys) : NULL, *ub0 = nst ? malloc(nw1 * sizeof *ub0) : NULL;
    for (size_t k = 0; k < nst; k++) stops[k].y = ys ? ys + k * n : NULL;
    eeh_status st = EEH_OK;
    if (!qf || !vf || !af || !q || !v || !a || !qs || !vs || !r || (slide && !win_ok) || !P || !kt || !ub || !F ||
        !cw || !g || !gc || !wd || !band || !wc || (nst && (!ys || !ub0))) {
        st = eeh_fail(err, EEH_E_NOMEM, "out of memory");
        goto done;
    }
    memcpy(qf, q0, n * sizeof *qf);
    if (v0) memcpy(vf, v0, n * sizeof *vf);
    if (!slide) {
        st = sys_build(&sy, &m->prof, m->M, m->C, m->K, m->f0, gdt, bdt2, NULL, cols, err);
        if (st != EEH_OK) goto done;
        stops_bind(stops, nst, &sy, NULL);
    }
    for (int i = 0; i < nw; i++) P[i] = P0[i];
    eeh_model_contacts(m, 0.0, g);

    size_t nsteps;
    if (eeh_step_count(m->t_end, dt, &nsteps) != 0) {
        st = eeh_fail(err, EEH_E_INPUT, "run of %g s at solver.dt = %g s: more than %g steps", m->t_end, dt,
                      EEH_MAX_STEPS);
        goto done;
    }
    for (size_t s = 0; s <= nsteps; s++) {
        double t = (double)s * dt;
        if (slide) {
            int changed = 0;
            if (eeh_window_update(&win, t, &changed)) {
                st = eeh_fail(err, EEH_E_NOMEM, "out of memory");
                goto done;
            }
            if (changed) {
                /* DOFs outside the window are clamped at rest; those inside
                 * continue from the full state */
                for (size_t i = 0; i < n; i++)
                    if (win.map[i] < 0) qf[i] = vf[i] = af[i] = 0.0;
                for (size_t k = 0; k < win.na; k++) {
                    q[k] = qf[win.dof[k]];
                    v[k] = vf[win.dof[k]];
                    a[k] = af[win.dof[k]];
                }
                st = sys_build(&sy, &win.prof, win.M, win.C, win.K, win.f0, gdt, bdt2, win.dof, cols, err);
                if (st != EEH_OK) goto done;
                stops_bind(stops, nst, &sy, win.map);
            }
        }
        if (s == 0) {
            /* start: static equilibrium, carried along (v0) or at rest; a = 0 */
            for (size_t k = 0; k < nst; k++)
                if (stops[k].bridge && m->store_v) m->store_v[stops[k].harv] = stops[k].V;
            if (obs->sample(obs->ctx, 0.0, qf, vf, af, P, g)) goto done;
            continue;
        }
        predict_restoring(&sy.CK, sy.f0, q, v, a, dt, cq, cv, qs, vs, r);
        if (m->force) m->force(m->force_ctx, t, r);
        eeh_model_contacts(m, t, g);
        for (int j = 0; j < nw; j++) {
            gc[j] = g[j];
            wd[j] = m->wheel[j].dof;
            if (slide) {
                for (int l = 0; l < 4; l++) gc[j].rdof[l] = (size_t)win.map[g[j].rdof[l]];
                if (wd[j] != EEH_NONE) wd[j] = (size_t)win.map[wd[j]];
            }
        }
        /* the contact flexibility from cached columns of A0^-1; with A0
         * symmetric, u_i^T A0^-1 r = (A0^-1 u_i) . r, so the free
         * acceleration z = A0^-1 r is never formed: one solve per step */
        for (int j = 0; j < nw; j++) eeh_wheel_cols_get(&sy.cc, &gc[j], wd[j], &wc[j]);
        for (int i = 0; i < nw; i++)
            ub[i] = eeh_cgeom_dot(m, &gc[i], wd[i], qs) + bdt2 * eeh_wheel_cols_dot(&gc[i], &wc[i], r);
        /* F = beta dt^2 U^T A0^-1 U: one car dense, a train banded (solve/flex.h) */
        int bp, bq;
        eeh_flex_band(m, nw, NULL, per_car, gc, wd, wc, F, band, &bp, &bq);
        for (int i = 0; i < nw; i++)
            for (int j = band[2 * i]; j < band[2 * i + 1]; j++) F[(size_t)i * nw + j] *= bdt2;
        if (eeh_contact_solve(m, gc, ub, F, per_car < nw ? band : NULL, P, kt, cw) != 0) {
            st = eeh_fail(err, EEH_E_DIVERGED, "wheel-rail contact iteration failed at t = %.6g s", t);
            goto done;
        }
        /* the end stops, in turn with the contacts (see stops_list) */
        if (nst) {
            double zc = 0, vc = 0;
            if (m->coil_motion) m->coil_motion(m->force_ctx, t, &zc, &vc);
            for (int i = 0; i < nw; i++) ub0[i] = ub[i];
            int it = 0, any = 0;
            for (size_t k = 0; k < nst; k++) stops[k].S = 0.0;
            for (;; it++) {
                double change = 0, big = 0;
                for (size_t k = 0; k < nst; k++) {
                    nm_stop *sk = &stops[k];
                    if (sk->ts == EEH_NONE) {
                        sk->I = 0.0;
                        continue;
                    }
                    /* y_k . r' with r' = r + sum_j u_j P_j + sum_{l != k} u_l S_l (A0 symmetric) */
                    double uy = u_dot(sk, sk->y), br = 0;
                    for (size_t i = 0; i < sy.n; i++) br += sk->y[i] * r[i];
                    for (int j = 0; j < nw; j++) br += P[j] * eeh_cgeom_dot(m, &gc[j], wd[j], sk->y);
                    for (size_t l = 0; l < nst; l++)
                        if (l != k && stops[l].ts != EEH_NONE) br += stops[l].S * u_dot(&stops[l], sk->y);
                    double S;
                    if (sk->bridge) {
                        double V0, Rs;
                        storage_law(p, sk->V, dt, &V0, &Rs);
                        S = bridge_solve(p, V0, Rs, u_dot(sk, vs) + gdt * br, gdt * uy, &sk->I);
                    } else {
                        double d0 = u_dot(sk, qs) - zc + bdt2 * br, e0 = u_dot(sk, vs) - vc + gdt * br;
                        S = stop_solve(p, d0, e0, bdt2 * uy, gdt * uy);
                    }
                    /* relative per element (stop forces in N, bridge voltages in V) */
                    change = fmax(change, fabs(S - sk->S) / (fabs(S) + 1e-300));
                    big = fmax(big, fabs(S));
                    sk->S = S;
                }
                if (big > 0) any = 1;
                if (!any || change <= 1e-9) break;
                if (it >= STOP_ITER) {
                    st = eeh_fail(err, EEH_E_DIVERGED,
                                  "end-stop / diode-bridge iteration did not converge at t = %.6g s (dt = %g s)", t, dt);
                    goto done;
                }
                if (nw == 0) continue;
                /* the contacts again under the stop forces */
                for (int i = 0; i < nw; i++) {
                    ub[i] = ub0[i];
                    for (size_t k = 0; k < nst; k++)
                        if (stops[k].ts != EEH_NONE && stops[k].S != 0)
                            ub[i] += bdt2 * stops[k].S * eeh_cgeom_dot(m, &gc[i], wd[i], stops[k].y);
                }
                if (eeh_contact_solve(m, gc, ub, F, per_car < nw ? band : NULL, P, kt, cw) != 0) {
                    st = eeh_fail(err, EEH_E_DIVERGED, "wheel-rail contact iteration failed at t = %.6g s", t);
                    goto done;
                }
            }
            for (size_t k = 0; k < nst; k++) {
                nm_stop *sk = &stops[k];
                if (sk->bridge) { /* the storage after the step */
                    double V0, Rs;
                    storage_law(p, sk->V, dt, &V0, &Rs);
                    if (p->storage != EEH_STORE_BATTERY) sk->V = V0 + Rs * fabs(sk->I);
                    if (m->store_v) m->store_v[sk->harv] = sk->V;
                }
                if (sk->ts == EEH_NONE || sk->S == 0) continue;
                r[sk->ts] += sk->S;
                if (sk->cs != EEH_NONE) r[sk->cs] -= sk->S;
            }
        }
        /* a = A0^-1 (r + sum_j u_j P_j), then the correctors */
        for (int j = 0; j < nw; j++) eeh_cgeom_axpy(&gc[j], wd[j], P[j], r);
        eeh_sky_solve_inv(sy.pr, sy.A, sy.dinv, r);
        const size_t ns = sy.n;
        int blown = 0;
        for (size_t i = 0; i < ns; i++) {
            double ai = r[i], qi = qs[i] + bdt2 * ai;
            a[i] = ai;
            q[i] = qi;
            v[i] = vs[i] + gdt * ai;
            blown |= !(fabs(qi) < 10.0); /* as eeh_state_bad */
        }
        if (slide)
            for (size_t k = 0; k < ns; k++) {
                size_t d = win.dof[k];
                qf[d] = q[k];
                vf[d] = v[k];
                af[d] = a[k];
            }
        *steps = s;
        if (blown) {
            st = eeh_fail(err, EEH_E_DIVERGED, "simulation diverged at t = %.6g s (dt = %g s)", t, dt);
            goto done;
        }
        if (obs->sample(obs->ctx, t, qf, vf, af, P, g)) goto done;
    }
done:
    sys_free(&sy);
    if (win_ok) eeh_window_free(&win);
    if (slide) {
        free(q);
        free(v);
        free(a);
    }
    free(qf);
    free(vf);
    free(af);
    free(qs);
    free(vs);
    free(r);
    free(P);
    free(kt);
    free(ub);
    free(F);
    free(cw);
    free(g);
    free(gc);
    free(wd);
    free(band);
    free(wc);
    free(ys);
    free(ub0);
    return st;
}

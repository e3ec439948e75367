/* cvode.c: the SUNDIALS integrator: CVODE, BDF, Newton with an exact linear solve.
 *
 * Why CVODE BDF with this linear solver: the FE rail is stiff (element modes
 * near 1e5 rad/s, Hertz contact ~ 1e9 N/m), so an explicit or Adams method
 * would be limited by stability, not accuracy; and the first-order form
 *     q' = v,   v' = M^-1 (f0 + sum u_i P_i(q) - C v - K q)
 * has a Jacobian that is neither banded nor sparse in a fixed pattern (M^-1
 * is dense, the contacts move). Its Newton matrix I - g J, however, is
 * solved exactly by
 *     (M + g C + g^2 (K + Kc)) z2 = M r2 - g (K + Kc) r1,   z1 = r1 + g z2
 * with the same skyline factorisation the Newmark scheme uses, plus the
 * contact tangents Kc = sum k_i u_i u_i^T through the contact flexibility
 * (Woodbury), the tangents taken at the current Newton iterate, the
 * columns A^-1 u_i from a column cache (solve/colcache.h) kept until the
 * next factorisation. That solve is CVODE's whole linear solver (a
 * one-application "iterative" SUNLinearSolver below): Newton on the exact
 * Newton matrix needs no Krylov iterations, so none are paid for (GMRES
 * took 1.04 iterations per Newton iteration on the default run, each with
 * a difference-quotient J v, i.e. one more right-hand side and its mass
 * solve, plus its orthogonalisation). Between factorisations the matrix
 * lags gamma; the correction is then scaled by 2 / (1 + gamma / gamma_p),
 * as CVODE does for its direct solvers.
 * The order is capped at 2: the rail's undamped high-frequency element modes
 * sit near the imaginary axis, where BDF3-5 are not stable at large steps
 * (measured on the default run: order 5 took 25x more steps than order 2).
 * State ordering: y = [q; v]. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_iterative.h>
#include <sundials/sundials_linearsolver.h>

#include "solve/colcache.h"
#include "solve/flex.h"
#include "linalg/dense.h"
#include "solve/integrator.h"
#include "solve/rowpair.h"

typedef struct cv_data {
    const eeh_model *m;
    size_t n;
    int nw;
    double *Mf, *Mdinv; /* factored M, its reciprocal pivots */
    double *A, *Adinv;  /* factored M + g C + g^2 K (preconditioner) */
    double gamma_p;     /* g of the current factorisation */
    eeh_colcache cc;    /* columns of A^-1 under the wheels, for the contact tangents */
    eeh_rowpair CK, MK; /* (C, K) and (M, K) as rows */
    double *rhs, *tmp;
    double rtol;        /* solver.rtol */
    const double *atol; /* 2n: absolute tolerances (displacements, velocities) */
    double *P;       /* nw: contact forces of the last RHS evaluation */
    eeh_cgeom *g;    /* nw: their geometry */
    double *k;       /* nw: scratch for the tangents */
    int *act;        /* nw: scratch, the wheels in contact */
    int per_car;     /* wheels of one car (nw: one car) */
    eeh_cgeom *ga;   /* nw: scratch, the geometry of the wheels in contact */
    size_t *wda;     /* nw: scratch, their wheel DOFs */
    eeh_wheel_cols *y; /* nw: scratch, their cached columns */
    double *S, *lam; /* nw x nw, nw: scratch of the Woodbury system */
    int *band;       /* 2 nw: scratch, S's band (solve/flex.h) */
    int failed;
} cv_data;

static void contact_forces(cv_data *d, double t, const double *q, double *k)
{
    const eeh_model *m = d->m;
    eeh_model_contacts(m, t, d->g);
    for (int i = 0; i < d->nw; i++) d->P[i] = eeh_wheel_force(m, i, &d->g[i], q, &k[i]);
}

static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *ud)
{
    cv_data *d = ud;
    const eeh_model *m = d->m;
    const size_t n = d->n;
    const double *q = N_VGetArrayPointer(y), *v = q + n;
    double *dq = N_VGetArrayPointer(ydot), *dv = dq + n;
    double *k = d->k;
    contact_forces(d, t, q, k);
    eeh_rowpair_lin2(&d->CK, -1.0, v, -1.0, q, m->f0, dv);
    for (int i = 0; i < d->nw; i++) eeh_cgeom_axpy(&d->g[i], m->wheel[i].dof, d->P[i], dv);
    if (m->force) m->force(m->force_ctx, t, dv);
    eeh_sky_solve_inv(&m->prof, d->Mf, d->Mdinv, dv);
    memcpy(dq, v, n * sizeof *dq);
    for (size_t i = 0; i < n; i++)
        if (!isfinite(dv[i])) return -1; /* unrecoverable */
    return 0;
}

static int psetup(sunrealtype t, N_Vector y, N_Vector fy, sunbooleantype jok, sunbooleantype *jcur,
                  sunrealtype gamma, void *ud)
{
    (void)t;
    (void)y;
    (void)fy;
    (void)jok;
    cv_data *d = ud;
    const eeh_model *m = d->m;
    for (size_t i = 0; i < m->prof.nnz; i++) d->A[i] = m->M[i] + gamma * m->C[i] + gamma * gamma * m->K[i];
    if (eeh_sky_factor_inv(&m->prof, d->A, d->Adinv)) return 1; /* recoverable: CVODE retries with a smaller step */
    eeh_colcache_reset(&d->cc, d->A, d->Adinv);
    d->gamma_p = gamma;
    *jcur = SUNTRUE;
    return 0;
}

/* Solve (A + g^2 sum k_i u_i u_i^T) x = b in place on b (Woodbury), with
 * the tangents k and the contact geometry d->g of the caller's
 * contact_forces; y_i = A^-1 u_i from the cached columns of A^-1 (valid
 * until the next psetup). The wheels in contact only; for a train U^T Y is
 * banded (solve/flex.h), so this costs O(wheels), and S = I + D U^T Y,
 * diagonally similar to an SPD matrix (D > 0, U^T Y SPD), is eliminated
 * without pivoting (eeh_small_band_solve). */
static int contact_woodbury(cv_data *d, const double *k, double *b)
{
    const eeh_model *m = d->m;
    const int nw = d->nw;
    double g2 = d->gamma_p * d->gamma_p;
    eeh_sky_solve_inv(&m->prof, d->A, d->Adinv, b);
    int *act = d->act, na = 0;
    for (int i = 0; i < nw; i++)
        if (k[i] > 0) act[na++] = i;
    if (!na) return 0;
    eeh_wheel_cols *y = d->y;
    for (int a = 0; a < na; a++) {
        d->ga[a] = d->g[act[a]];
        d->wda[a] = m->wheel[act[a]].dof;
        eeh_wheel_cols_get(&d->cc, &d->ga[a], d->wda[a], &y[a]);
    }
    /* (I + D U^T Y) lambda = D U^T z, x = z - Y lambda, D = g^2 diag(k) */
    double *S = d->S, *lam = d->lam;
    int bp, bq;
    eeh_flex_band(m, na, act, d->per_car, d->ga, d->wda, y, S, d->band, &bp, &bq);
    for (int a = 0; a < na; a++) {
        double Di = g2 * k[act[a]];
        lam[a] = Di * eeh_cgeom_dot(m, &d->ga[a], d->wda[a], b);
        double *Sa = S + (size_t)a * na;
        for (int c = a - bp > 0 ? a - bp : 0, ce = a + bq < na ? a + bq + 1 : na; c < ce; c++)
            Sa[c] = (a == c) + Di * Sa[c];
    }
    if ((d->per_car < na ? eeh_small_band_solve(na, bp, bq, S, lam) : eeh_small_solve(na, S, lam)) != 0) return 1;
    for (int a = 0; a < na; a++)
        for (int l = 0; l < 5; l++) {
            const eeh_column *c = y[a].c[l];
            if (!c) continue;
            double f = lam[a] * (l < 4 ? d->ga[a].N[l] : -1.0);
            for (size_t i = c->lo; i < c->hi; i++) b[i] -= f * c->v[i];
        }
    return 0;
}

static int psolve(sunrealtype t, N_Vector y, N_Vector fy, N_Vector r, N_Vector z, sunrealtype gamma,
                  sunrealtype delta, int lr, void *ud)
{
    (void)fy;
    (void)delta;
    (void)lr;
    cv_data *d = ud;
    const eeh_model *m = d->m;
    const size_t n = d->n;
    const double g = d->gamma_p;
    const double *q = N_VGetArrayPointer(y);
    const double *r1 = N_VGetArrayPointer(r), *r2 = r1 + n;
    double *z1 = N_VGetArrayPointer(z), *z2 = z1 + n;
    double *k = d->k;
    /* b = M r2 - g (K + Kc) r1 */
    eeh_rowpair_lin2(&d->MK, 1.0, r2, -g, r1, NULL, d->tmp);
    contact_forces(d, t, q, k);
    for (int i = 0; i < d->nw; i++)
        if (k[i] > 0) {
            size_t wd = m->wheel[i].dof;
            eeh_cgeom_axpy(&d->g[i], wd, -g * k[i] * eeh_cgeom_dot(m, &d->g[i], wd, r1), d->tmp);
        }
    if (contact_woodbury(d, k, d->tmp)) return 1;
    double sc = gamma == g ? 1.0 : 2.0 / (1.0 + gamma / g);
    for (size_t i = 0; i < n; i++) {
        z2[i] = sc * d->tmp[i];
        z1[i] = sc * (r1[i] + g * d->tmp[i]);
    }
    return 0;
}

/* The linear solver: one application of the preconditioner (exact for the
 * Newton matrix of the factorised gamma). Typed ITERATIVE (matrix-free) so
 * CVODE hands it its preconditioner set-up and solve wrappers. */
typedef struct oneshot {
    void *P_data;
    SUNPSetupFn pset;
    SUNPSolveFn psol;
    int last;
} oneshot;

static SUNLinearSolver_Type os_type(SUNLinearSolver S)
{
    (void)S;
    return SUNLINEARSOLVER_ITERATIVE;
}
static SUNLinearSolver_ID os_id(SUNLinearSolver S)
{
    (void)S;
    return SUNLINEARSOLVER_CUSTOM;
}
static int os_setatimes(SUNLinearSolver S, void *A_data, SUNATimesFn f)
{
    (void)S;
    (void)A_data;
    (void)f;
    return SUNLS_SUCCESS;
}
static int os_setprec(SUNLinearSolver S, void *P_data, SUNPSetupFn pset, SUNPSolveFn psol)
{
    oneshot *o = S->content;
    o->P_data = P_data;
    o->pset = pset;
    o->psol = psol;
    return SUNLS_SUCCESS;
}
static int os_init(SUNLinearSolver S)
{
    (void)S;
    return SUNLS_SUCCESS;
}
static int os_setup(SUNLinearSolver S, SUNMatrix A)
{
    (void)A;
    oneshot *o = S->content;
    int r = o->pset ? o->pset(o->P_data) : 0;
    o->last = r == 0 ? SUNLS_SUCCESS : r > 0 ? SUNLS_PSET_FAIL_REC : SUNLS_PSET_FAIL_UNREC;
    return o->last;
}
static int os_solve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, sunrealtype tol)
{
    (void)A;
    oneshot *o = S->content;
    int r = o->psol(o->P_data, b, x, tol, SUN_PREC_LEFT);
    o->last = r == 0 ? SUNLS_SUCCESS : r > 0 ? SUNLS_PSOLVE_FAIL_REC : SUNLS_PSOLVE_FAIL_UNREC;
    return o->last;
}
static int os_numiters(SUNLinearSolver S)
{
    (void)S;
    return 1;
}
static sunrealtype os_resnorm(SUNLinearSolver S)
{
    (void)S;
    return 0.0;
}
static sunindextype os_lastflag(SUNLinearSolver S) { return ((oneshot *)S->content)->last; }
static int os_free(SUNLinearSolver S)
{
    if (!S) return SUNLS_SUCCESS;
    free(S->content);
    S->content = NULL;
    SUNLinSolFreeEmpty(S);
    return SUNLS_SUCCESS;
}

static SUNLinearSolver oneshot_create(SUNContext ctx)
{
    SUNLinearSolver S = SUNLinSolNewEmpty(ctx);
    if (!S) return NULL;
    S->content = calloc(1, sizeof(oneshot));
    if (!S->content) {
        SUNLinSolFreeEmpty(S);
        return NULL;
    }
    S->ops->gettype = os_type;
    S->ops->getid = os_id;
    S->ops->setatimes = os_setatimes;
    S->ops->setpreconditioner = os_setprec;
    S->ops->initialize = os_init;
    S->ops->setup = os_setup;
    S->ops->solve = os_solve;
    S->ops->numiters = os_numiters;
    S->ops->resnorm = os_resnorm;
    S->ops->lastflag = os_lastflag;
    S->ops->free = os_free;
    return S;
}

/* CVODE's vector arithmetic (norms, linear sums, the Nordsieck updates)
 * through N_Vector ops we supply on the state vector, which every vector
 * CVODE clones from it inherits. The serial N_Vector of the distributed
 * SUNDIALS is built without optimisation (each sum goes through a stack
 * slot: 8 ns per element for a weighted norm, 41 % of a default CVODE run
 * after the linear solver above); these are the same operations as plain
 * loops, the reductions with four partial sums. */
#define NV_N(v) ((size_t)N_VGetLength_Serial(v))
#define NV_D(v) NV_DATA_S(v)

static void nv_linearsum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z)
{
    size_t n = NV_N(x);
    const double *xd = NV_D(x), *yd = NV_D(y);
    double *zd = NV_D(z);
    for (size_t i = 0; i < n; i++) zd[i] = a * xd[i] + b * yd[i];
}
static void nv_const(sunrealtype c, N_Vector z)
{
    size_t n = NV_N(z);
    double *zd = NV_D(z);
    for (size_t i = 0; i < n; i++) zd[i] = c;
}
static void nv_prod(N_Vector x, N_Vector y, N_Vector z)
{
    size_t n = NV_N(x);
    const double *xd = NV_D(x), *yd = NV_D(y);
    double *zd = NV_D(z);
    for (size_t i = 0; i < n; i++) zd[i] = xd[i] * yd[i];
}
static void nv_div(N_Vector x, N_Vector y, N_Vector z)
{
    size_t n = NV_N(x);
    const double *xd = NV_D(x), *yd = NV_D(y);
    double *zd = NV_D(z);
    for (size_t i = 0; i < n; i++) zd[i] = xd[i] / yd[i];
}
static void nv_scale(sunrealtype c, N_Vector x, N_Vector z)
{
    size_t n = NV_N(x);
    const double *xd = NV_D(x);
    double *zd = NV_D(z);
    for (size_t i = 0; i < n; i++) zd[i] = c * xd[i];
}
static void nv_abs(N_Vector x, N_Vector z)
{
    size_t n = NV_N(x);
    const double *xd = NV_D(x);
    double *zd = NV_D(z);
    for (size_t i = 0; i < n; i++) zd[i] = fabs(xd[i]);
}
static void nv_inv(N_Vector x, N_Vector z)
{
    size_t n = NV_N(x);
    const double *xd = NV_D(x);
    double *zd = NV_D(z);
    for (size_t i = 0; i < n; i++) zd[i] = 1.0 / xd[i];
}
static void nv_addconst(N_Vector x, sunrealtype b, N_Vector z)
{
    size_t n = NV_N(x);
    const double *xd = NV_D(x);
    double *zd = NV_D(z);
    for (size_t i = 0; i < n; i++) zd[i] = xd[i] + b;
}
static sunrealtype nv_dotprod(N_Vector x, N_Vector y)
{
    size_t n = NV_N(x), i = 0;
    const double *xd = NV_D(x), *yd = NV_D(y);
    double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
    for (; i + 4 <= n; i += 4) {
        s0 += xd[i] * yd[i];
        s1 += xd[i + 1] * yd[i + 1];
        s2 += xd[i + 2] * yd[i + 2];
        s3 += xd[i + 3] * yd[i + 3];
    }
    for (; i < n; i++) s0 += xd[i] * yd[i];
    return (s0 + s1) + (s2 + s3);
}
static sunrealtype nv_maxnorm(N_Vector x)
{
    size_t n = NV_N(x);
    const double *xd = NV_D(x);
    double m = 0;
    for (size_t i = 0; i < n; i++) m = fabs(xd[i]) > m ? fabs(xd[i]) : m;
    return m;
}
static sunrealtype nv_wsqrsum(N_Vector x, N_Vector w)
{
    size_t n = NV_N(x), i = 0;
    const double *xd = NV_D(x), *wd = NV_D(w);
    double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
    for (; i + 4 <= n; i += 4) {
        double a = xd[i] * wd[i], b = xd[i + 1] * wd[i + 1], c = xd[i + 2] * wd[i + 2], d = xd[i + 3] * wd[i + 3];
        s0 += a * a;
        s1 += b * b;
        s2 += c * c;
        s3 += d * d;
    }
    for (; i < n; i++) {
        double a = xd[i] * wd[i];
        s0 += a * a;
    }
    return (s0 + s1) + (s2 + s3);
}
static sunrealtype nv_wrmsnorm(N_Vector x, N_Vector w) { return sqrt(nv_wsqrsum(x, w) / (double)NV_N(x)); }
static int nv_linearcombination(int nv, sunrealtype *c, N_Vector *X, N_Vector z)
{
    size_t n = NV_N(z);
    double *zd = NV_D(z);
    /* z may be X[0] (z = c0 z + sum_k ck X[k]) */
    const double *x0 = NV_D(X[0]);
    for (size_t i = 0; i < n; i++) zd[i] = c[0] * x0[i];
    for (int k = 1; k < nv; k++) {
        const double *xk = NV_D(X[k]);
        double ck = c[k];
        for (size_t i = 0; i < n; i++) zd[i] += ck * xk[i];
    }
    return 0;
}
static int nv_scaleaddmulti(int nv, sunrealtype *a, N_Vector x, N_Vector *Y, N_Vector *Z)
{
    size_t n = NV_N(x);
    const double *xd = NV_D(x);
    for (int k = 0; k < nv; k++) {
        const double *yd = NV_D(Y[k]);
        double *zd = NV_D(Z[k]), ak = a[k];
        for (size_t i = 0; i < n; i++) zd[i] = ak * xd[i] + yd[i];
    }
    return 0;
}

/* The error weights 1 / (rtol |y_i| + atol_i), as CVODE computes them for
 * CVodeSVtolerances (abs, linear sum, min, inv: four passes, the min in the
 * unoptimised serial N_Vector), in one pass with the same arithmetic. */
static int ewt_fn(N_Vector y, N_Vector w, void *ud)
{
    const cv_data *d = ud;
    size_t n = NV_N(y);
    const double *yd = NV_D(y), *at = d->atol;
    double *wd = NV_D(w), rt = d->rtol;
    int bad = 0;
    for (size_t i = 0; i < n; i++) {
        double e = rt * fabs(yd[i]) + at[i];
        bad |= !(e > 0);
        wd[i] = 1.0 / e;
    }
    return bad ? -1 : 0;
}

static void fast_ops(N_Vector v)
{
    v->ops->nvlinearsum = nv_linearsum;
    v->ops->nvconst = nv_const;
    v->ops->nvprod = nv_prod;
    v->ops->nvdiv = nv_div;
    v->ops->nvscale = nv_scale;
    v->ops->nvabs = nv_abs;
    v->ops->nvinv = nv_inv;
    v->ops->nvaddconst = nv_addconst;
    v->ops->nvdotprod = nv_dotprod;
    v->ops->nvdotprodlocal = nv_dotprod;
    v->ops->nvmaxnorm = nv_maxnorm;
    v->ops->nvmaxnormlocal = nv_maxnorm;
    v->ops->nvwrmsnorm = nv_wrmsnorm;
    v->ops->nvwsqrsumlocal = nv_wsqrsum;
    v->ops->nvlinearcombination = nv_linearcombination;
    v->ops->nvscaleaddmulti = nv_scaleaddmulti;
}

eeh_status eeh_cvode_run(const eeh_model *m, const double *q0, const double *v0, const double *P0,
                         const eeh_observer *obs, size_t *steps, eeh_error *err)
{
    const eeh_params *p = &m->p;
    const size_t n = m->n;
    *steps = 0;
    eeh_status st = EEH_OK;
    SUNContext ctx = NULL;
    N_Vector y = NULL, atol = NULL, yd = NULL;
    SUNLinearSolver LS = NULL;
    void *mem = NULL;
    cv_data d = {0};
    d.m = m;
    d.n = n;
    d.nw = m->n_wheels;
    d.Mf = malloc(m->prof.nnz * sizeof *d.Mf);
    d.A = malloc(m->prof.nnz * sizeof *d.A);
    d.Mdinv = malloc(n * sizeof *d.Mdinv);
    d.Adinv = malloc(n * sizeof *d.Adinv);
    d.rhs = malloc(n * sizeof *d.rhs);
    d.tmp = malloc(n * sizeof *d.tmp);
    const size_t nw1 = d.nw > 0 ? (size_t)d.nw : 1;
    d.P = calloc(nw1, sizeof *d.P);
    d.g = malloc(nw1 * sizeof *d.g);
    d.k = malloc(nw1 * sizeof *d.k);
    d.act = malloc(nw1 * sizeof *d.act);
    d.y = malloc(nw1 * sizeof *d.y);
    d.S = malloc(nw1 * nw1 * sizeof *d.S);
    d.lam = malloc(nw1 * sizeof *d.lam);
    d.ga = malloc(nw1 * sizeof *d.ga);
    d.wda = malloc(nw1 * sizeof *d.wda);
    d.band = malloc(2 * nw1 * sizeof *d.band);
    d.per_car = eeh_flex_per_car(m);
    /* cached columns: as newmark.c, 10 per wheel of a train */
    int cc_ok = eeh_colcache_init(&d.cc, &m->prof, m->n_wheels > 4 ? 10 * (size_t)m->n_wheels : 40) == 0;
    int ck_ok = eeh_rowpair_from_sky(&d.CK, &m->prof, m->C, m->K) == 0,
        mk_ok = eeh_rowpair_from_sky(&d.MK, &m->prof, m->M, m->K) == 0;
    if (!d.Mf || !d.A || !d.Mdinv || !d.Adinv || !d.rhs || !d.tmp || !d.P || !d.g || !d.k || !d.act || !d.y ||
        !d.S || !d.lam || !d.ga || !d.wda || !d.band || !cc_ok || !ck_ok || !mk_ok) {
        st = eeh_fail(err, EEH_E_NOMEM, "out of memory");
        goto done;
    }
    memcpy(d.Mf, m->M, m->prof.nnz * sizeof *d.Mf);
    if (eeh_sky_factor_inv(&m->prof, d.Mf, d.Mdinv)) {
        st = eeh_fail(err, EEH_E_SOLVER, "cvode: singular mass matrix");
        goto done;
    }
    if (SUNContext_Create(NULL, &ctx)) {
        st = eeh_fail(err, EEH_E_SOLVER, "cvode: SUNContext_Create failed");
        goto done;
    }
    y = N_VNew_Serial((sunindextype)(2 * n), ctx);
    atol = N_VNew_Serial((sunindextype)(2 * n), ctx);
    yd = N_VNew_Serial((sunindextype)(2 * n), ctx);
    if (!y || !atol || !yd) {
        st = eeh_fail(err, EEH_E_NOMEM, "cvode: out of memory");
        goto done;
    }
    fast_ops(y);
    fast_ops(atol);
    fast_ops(yd);
    double *yv = N_VGetArrayPointer(y), *av = N_VGetArrayPointer(atol);
    for (size_t i = 0; i < n; i++) {
        yv[i] = q0[i];
        yv[n + i] = v0 ? v0[i] : 0.0;
        av[i] = p->atol;
        av[n + i] = p->atol * 1000.0;
    }
    mem = CVodeCreate(CV_BDF, ctx);
    d.rtol = p->rtol;
    d.atol = av;
    if (!mem || CVodeInit(mem, rhs, 0.0, y) || CVodeWFtolerances(mem, ewt_fn) ||
        CVodeSetUserData(mem, &d) || CVodeSetMaxNumSteps(mem, 100000) || CVodeSetMaxStep(mem, p->dt) ||
        CVodeSetMaxOrd(mem, 2)) {
        st = eeh_fail(err, EEH_E_SOLVER, "cvode: initialisation failed");
        goto done;
    }
    LS = oneshot_create(ctx);
    if (!LS || CVodeSetLinearSolver(mem, LS, NULL) || CVodeSetPreconditioner(mem, psetup, psolve)) {
        st = eeh_fail(err, EEH_E_SOLVER, "cvode: linear solver set-up failed");
        goto done;
    }
    double *a = N_VGetArrayPointer(yd) + n;
    memset(N_VGetArrayPointer(yd), 0, 2 * n * sizeof(double));
    eeh_model_contacts(m, 0.0, d.g); /* overwritten by the first RHS evaluation */
    if (obs->sample(obs->ctx, 0.0, yv, yv + n, a, P0, d.g)) goto done;
    size_t nout;
    if (eeh_step_count(m->t_end, p->dt, &nout) != 0) {
        st = eeh_fail(err, EEH_E_INPUT, "run of %g s at solver.dt = %g s: more than %g steps", m->t_end, p->dt,
                      EEH_MAX_STEPS);
        goto done;
    }
    for (size_t s = 1; s <= nout; s++) {
        double tout = (double)s * p->dt, tret = 0;
        int flag = CVode(mem, tout, y, &tret, CV_NORMAL);
        if (flag < 0) {
            st = eeh_fail(err, flag == CV_RHSFUNC_FAIL ? EEH_E_DIVERGED : EEH_E_SOLVER,
                          "cvode failed at t = %.6g s: %s", tret, CVodeGetReturnFlagName(flag));
            goto done;
        }
        yv = N_VGetArrayPointer(y);
        if (eeh_state_bad(yv, n)) {
            st = eeh_fail(err, EEH_E_DIVERGED, "simulation diverged at t = %.6g s", tret);
            goto done;
        }
        if (rhs(tret, y, yd, &d)) { /* the forces (d.P) and gaps (d.g) at the output state */
            st = eeh_fail(err, EEH_E_DIVERGED, "simulation diverged at t = %.6g s", tret);
            goto done;
        }
        /* The accelerations: the derivative of CVODE's own interpolant of
         * the velocities at tout, not the right-hand side at the
         * interpolated state. That state is an interpolant between steps,
         * and the stiff terms (rail pads, Hertz contact) turn its small
         * error into one-sample spikes of the rail acceleration: the
         * default problem's rail_acc_max read 29.3 m/s^2 at dt = 1e-4 s
         * against 15.4-15.6 m/s^2 at finer dt (tests/solve/
         * test_integrators_agree.c). Forces and gaps are smooth in the
         * state and stay those of the RHS. */
        if (CVodeGetDky(mem, tret, 1, yd) != CV_SUCCESS) {
            st = eeh_fail(err, EEH_E_SOLVER, "cvode: no interpolant at t = %.6g s", tret);
            goto done;
        }
        if (obs->sample(obs->ctx, tret, yv, yv + n, a, d.P, d.g)) goto done;
    }
    long nst = 0;
    CVodeGetNumSteps(mem, &nst);
    *steps = (size_t)nst;
done:
    if (mem) CVodeFree(&mem);
    if (LS) SUNLinSolFree(LS);
    if (y) N_VDestroy(y);
    if (atol) N_VDestroy(atol);
    if (yd) N_VDestroy(yd);
    if (ctx) SUNContext_Free(&ctx);
    free(d.Mf);
    free(d.A);
    free(d.Mdinv);
    free(d.Adinv);
    free(d.rhs);
    free(d.tmp);
    free(d.P);
    free(d.g);
    free(d.k);
    free(d.act);
    free(d.y);
    free(d.S);
    free(d.lam);
    free(d.ga);
    free(d.wda);
    free(d.band);
    if (cc_ok) eeh_colcache_free(&d.cc);
    if (ck_ok) eeh_rowpair_free(&d.CK);
    if (mk_ok) eeh_rowpair_free(&d.MK);
    return st;
}

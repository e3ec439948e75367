/* cvode.c: the SUNDIALS integrator: CVODE, BDF, Newton-GMRES.
 *
 * Why CVODE BDF with a Krylov solver: the FE rail is stiff (element modes
 * near 1e5 rad/s, Hertz contact ~ 1e9 N/m), so an explicit or Adams method
 * would be limited by stability, not accuracy; and the first-order form
 *     q' = v,   v' = M^-1 (f0 + sum u_i P_i(q) - C v - K q)
 * has a Jacobian that is neither banded nor sparse in a fixed pattern (M^-1
 * is dense, the contacts move). Its Newton matrix I - g J, however, is
 * solved exactly by
 *     (M + g C + g^2 (K + Kc)) z2 = M r2 - g (K + Kc) r1,   z1 = r1 + g z2
 * with the same skyline factorisation the Newmark scheme uses, plus the
 * contact tangents Kc = sum k_i u_i u_i^T through the contact flexibility
 * (Woodbury). Used as GMRES's preconditioner it makes GMRES converge in one
 * or two iterations while CVODE keeps its own error control.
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
#include <sunlinsol/sunlinsol_spgmr.h>

#include "solve/contact.h"
#include "solve/integrator.h"

typedef struct cv_data {
    const eeh_model *m;
    size_t n;
    int nw;
    double *Mf;      /* factored M */
    double *A;       /* factored M + g C + g^2 K (preconditioner) */
    double gamma_p;  /* g of the current factorisation */
    double *rhs, *tmp, *Y;
    double P[4];     /* contact forces of the last RHS evaluation */
    eeh_cgeom g[4];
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
    double k[4];
    contact_forces(d, t, q, k);
    memcpy(dv, m->f0, n * sizeof *dv);
    eeh_sky_muladd(&m->prof, m->C, -1.0, v, dv);
    eeh_sky_muladd(&m->prof, m->K, -1.0, q, dv);
    for (int i = 0; i < d->nw; i++) eeh_cgeom_axpy(&d->g[i], m->wheel[i].dof, d->P[i], dv);
    if (m->force) m->force(m->force_ctx, t, dv);
    eeh_sky_solve(&m->prof, d->Mf, dv);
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
    if (eeh_sky_factor(&m->prof, d->A)) return 1; /* recoverable: CVODE retries with a smaller step */
    d->gamma_p = gamma;
    *jcur = SUNTRUE;
    return 0;
}

/* Solve (A + g^2 sum k_i u_i u_i^T) x = b in place on b (Woodbury), with
 * the tangents k and the contact geometry d->g of the caller's
 * contact_forces. */
static int contact_woodbury(cv_data *d, const double *k, double *b)
{
    const eeh_model *m = d->m;
    const size_t n = d->n;
    const int nw = d->nw;
    double g2 = d->gamma_p * d->gamma_p;
    eeh_sky_solve(&m->prof, d->A, b);
    int act[4], na = 0;
    for (int i = 0; i < nw; i++)
        if (k[i] > 0) act[na++] = i;
    if (!na) return 0;
    for (int a = 0; a < na; a++) {
        double *y = d->Y + (size_t)a * n;
        memset(y, 0, n * sizeof *y);
        eeh_cgeom_axpy(&d->g[act[a]], m->wheel[act[a]].dof, 1.0, y);
        eeh_sky_solve(&m->prof, d->A, y);
    }
    /* (I + D U^T Y) lambda = D U^T z, x = z - Y lambda, D = g^2 diag(k) */
    double S[16], lam[4];
    for (int a = 0; a < na; a++) {
        int i = act[a];
        double Di = g2 * k[i];
        lam[a] = Di * eeh_cgeom_dot(m, &d->g[i], m->wheel[i].dof, b);
        for (int c = 0; c < na; c++)
            S[a * na + c] = (a == c) + Di * eeh_cgeom_dot(m, &d->g[i], m->wheel[i].dof, d->Y + (size_t)c * n);
    }
    if (eeh_small_solve(na, S, lam)) return 1;
    for (int a = 0; a < na; a++) {
        const double *y = d->Y + (size_t)a * n;
        for (size_t i = 0; i < n; i++) b[i] -= lam[a] * y[i];
    }
    return 0;
}

static int psolve(sunrealtype t, N_Vector y, N_Vector fy, N_Vector r, N_Vector z, sunrealtype gamma,
                  sunrealtype delta, int lr, void *ud)
{
    (void)fy;
    (void)gamma;
    (void)delta;
    (void)lr;
    cv_data *d = ud;
    const eeh_model *m = d->m;
    const size_t n = d->n;
    const double g = d->gamma_p;
    const double *q = N_VGetArrayPointer(y);
    const double *r1 = N_VGetArrayPointer(r), *r2 = r1 + n;
    double *z1 = N_VGetArrayPointer(z), *z2 = z1 + n;
    double k[4];
    /* b = M r2 - g (K + Kc) r1 */
    eeh_sky_mul(&m->prof, m->M, r2, d->tmp);
    eeh_sky_muladd(&m->prof, m->K, -g, r1, d->tmp);
    contact_forces(d, t, q, k);
    for (int i = 0; i < d->nw; i++)
        if (k[i] > 0) {
            size_t wd = m->wheel[i].dof;
            eeh_cgeom_axpy(&d->g[i], wd, -g * k[i] * eeh_cgeom_dot(m, &d->g[i], wd, r1), d->tmp);
        }
    if (contact_woodbury(d, k, d->tmp)) return 1;
    for (size_t i = 0; i < n; i++) {
        z2[i] = d->tmp[i];
        z1[i] = r1[i] + g * d->tmp[i];
    }
    return 0;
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
    d.rhs = malloc(n * sizeof *d.rhs);
    d.tmp = malloc(n * sizeof *d.tmp);
    d.Y = malloc((size_t)(d.nw ? d.nw : 1) * n * sizeof *d.Y);
    if (!d.Mf || !d.A || !d.rhs || !d.tmp || !d.Y) {
        st = eeh_fail(err, EEH_E_NOMEM, "out of memory");
        goto done;
    }
    memcpy(d.Mf, m->M, m->prof.nnz * sizeof *d.Mf);
    if (eeh_sky_factor(&m->prof, d.Mf)) {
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
    double *yv = N_VGetArrayPointer(y), *av = N_VGetArrayPointer(atol);
    for (size_t i = 0; i < n; i++) {
        yv[i] = q0[i];
        yv[n + i] = v0 ? v0[i] : 0.0;
        av[i] = p->atol;
        av[n + i] = p->atol * 1000.0;
    }
    mem = CVodeCreate(CV_BDF, ctx);
    if (!mem || CVodeInit(mem, rhs, 0.0, y) || CVodeSVtolerances(mem, p->rtol, atol) ||
        CVodeSetUserData(mem, &d) || CVodeSetMaxNumSteps(mem, 100000) || CVodeSetMaxStep(mem, p->dt) ||
        CVodeSetMaxOrd(mem, 2)) {
        st = eeh_fail(err, EEH_E_SOLVER, "cvode: initialisation failed");
        goto done;
    }
    LS = SUNLinSol_SPGMR(y, SUN_PREC_LEFT, 10, ctx);
    if (!LS || CVodeSetLinearSolver(mem, LS, NULL) || CVodeSetPreconditioner(mem, psetup, psolve)) {
        st = eeh_fail(err, EEH_E_SOLVER, "cvode: linear solver set-up failed");
        goto done;
    }
    double *a = N_VGetArrayPointer(yd) + n;
    memset(N_VGetArrayPointer(yd), 0, 2 * n * sizeof(double));
    eeh_cgeom g0[4];
    eeh_model_contacts(m, 0.0, g0);
    if (obs->sample(obs->ctx, 0.0, yv, yv + n, a, P0, g0)) goto done;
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
        if (rhs(tret, y, yd, &d)) {
            st = eeh_fail(err, EEH_E_DIVERGED, "simulation diverged at t = %.6g s", tret);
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
    free(d.rhs);
    free(d.tmp);
    free(d.Y);
    return st;
}

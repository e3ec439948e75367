/* oneway.c: the one-way fast path: the lever alone, driven by the rail and
 * slab motion recorded in a run without the EEH.
 *
 * The lever model is the one of the coupled run (model/lever.c, same
 * elements) with DOF 0 = rail at the near end and DOF 1 = slab at the hinge
 * (and the coil). Both are prescribed: their rows and columns are taken out
 * of M, C, K (unit mass left on the diagonal, zero load, so they stay at
 * zero inside the integrator) and their coupling terms go to the right-hand
 * side through the model's force hook,
 *     f_lever(t) -= M_lp a_p(t) + C_lp v_p(t) + K_lp q_p(t),
 * so the same Newmark code integrates it. The recorded samples sit on the
 * same time grid (same solver.dt), so the drive is read, not interpolated,
 * in the default case. Harvester k of an array is driven by the rail and
 * slab channels recorded at its place (z_rail_k, ..., observe/channels.h):
 * in one-way coupling the harvesters of an array do not see each other.
 *
 * Error estimate (eeh_oneway_error): one-way ignores the rail's response to
 * the force F the lever exerts on it. That response is about F / Z, with Z
 * the rail's point impedance; relative to the rail velocity it is
 *     eps = rms(F) / (|Z(w_c)| rms(v_rail)),
 * where Z is the point impedance of an infinite Euler-Bernoulli rail on a
 * continuous viscoelastic foundation (the supports smeared: pad in series
 * with the layers below per rail seat, divided by the spacing; pad damping),
 * |Z| = 8 EI |lambda|^3 / w with lambda^4 = (k_f + i w c_f - m w^2) / (4 EI),
 * at the force's centroid frequency w_F = rms(dF/dt) / rms(F).
 * PAF and power go with the velocity squared, so oneway_error = 2 eps.
 * Its calibration against two-way runs is in tests/sim/test_eeh.c. */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "model/lever.h"
#include "model/model.h"
#include "observe/channels.h"
#include "observe/harvest.h"
#include "sim/companion.h"
#include "solve/integrator.h"

typedef struct coupling {
    size_t row;   /* lever DOF */
    int col;      /* 0 = rail, 1 = slab */
    double m, c, k;
} coupling;

typedef struct drive {
    const eeh_trace *base;
    int cz[2], cv[2], ca[2]; /* channels of rail and slab (-1: ground) */
    double dt;
    size_t nc;
    coupling *e;
} drive;

static void prescribed(const drive *d, double t, double q[2], double v[2], double a[2])
{
    const eeh_trace *b = d->base;
    double x = t / d->dt;
    size_t i = (size_t)floor(x + 1e-9);
    double w = x - (double)i;
    if (fabs(w) < 1e-9) w = 0;
    if (i + 1 >= b->n_samples) {
        i = b->n_samples - 1;
        w = 0;
    }
    for (int k = 0; k < 2; k++) {
        if (d->cz[k] < 0) {
            q[k] = v[k] = a[k] = 0;
            continue;
        }
        double q0 = eeh_trace_at(b, i, d->cz[k]), v0 = eeh_trace_at(b, i, d->cv[k]), a0 = eeh_trace_at(b, i, d->ca[k]);
        if (w != 0) {
            q0 += w * (eeh_trace_at(b, i + 1, d->cz[k]) - q0);
            v0 += w * (eeh_trace_at(b, i + 1, d->cv[k]) - v0);
            a0 += w * (eeh_trace_at(b, i + 1, d->ca[k]) - a0);
        }
        q[k] = q0;
        v[k] = v0;
        a[k] = a0;
    }
}

static void drive_force(const void *ctx, double t, double *f)
{
    const drive *d = ctx;
    double q[2], v[2], a[2];
    prescribed(d, t, q, v, a);
    for (size_t i = 0; i < d->nc; i++) {
        const coupling *e = &d->e[i];
        f[e->row] -= e->m * a[e->col] + e->c * v[e->col] + e->k * q[e->col];
    }
}

static const char *const ow_names[] = {"t", "z_rail", "v_rail", "z_tip", "v_tip", "F_harvester", "P_electric",
                                       "I_coil", "U_oc", "U_load", "M_lever", "F_lever_rail", "M_hinge", "V_store"};
static const char *const ow_units[] = {"s", "m", "m/s", "m", "m/s", "N", "W", "A", "V", "V", "N m", "N", "N m", "V"};
/* the channels always recorded, then M_hinge with the fatigue figures and
 * V_store with the bridge, each only when on */
#define OW_NCH 12
#define OW_NCH_MAX 14

/* the coil sits on the slab at the hinge (DOF 1, prescribed): the end
 * stops' offset */
static void drive_coil(const void *ctx, double t, double *z, double *v)
{
    double q[2], vv[2], a[2];
    prescribed(ctx, t, q, vv, a);
    *z = q[1];
    *v = vv[1];
}

typedef struct obs_ctx {
    const eeh_model *m;
    const drive *d;
    double *qf, *vf;          /* full state with the prescribed DOFs filled in */
    size_t nr;                /* nonzero entries of the rail row (DOF 0) before decoupling */
    const size_t *rj;         /* their columns */
    const double *r0[3];      /* their values in M, C, K */
    eeh_harv_acc acc;
    double t0, t1, F2, v2;    /* window; sums of F^2 and (v_rail - v_slab)^2 */
    double Fd2, F_prev, t_prev; /* sum of (dF/dt)^2 (backward differences); previous sample */
    size_t nF;
    eeh_trace *tr;
    int col[OW_NCH_MAX]; /* the trace column of each ow_names channel, -1 when not recorded */
    double store_v[EEH_MAX_EEH]; /* V, from the integrator (eeh_model.store_v) */
    int failed;
} obs_ctx;


static int ow_sample(void *ctx, double t, const double *q, const double *v, const double *a, const double *P,
                     const eeh_cgeom *g)
{
    (void)P;
    (void)g;
    obs_ctx *o = ctx;
    const eeh_model *m = o->m;
    double qp[2], vp[2], ap[2];
    prescribed(o->d, t, qp, vp, ap);
    memcpy(o->qf, q, m->n * sizeof *q);
    memcpy(o->vf, v, m->n * sizeof *v);
    o->qf[0] = qp[0];
    o->qf[1] = qp[1];
    o->vf[0] = vp[0];
    o->vf[1] = vp[1];
    eeh_harv_sample hs;
    eeh_harvester_sample(m, &m->att[0], o->qf, o->vf, &hs);
    if (o->acc.bridge) hs.v_store = o->store_v[0];
    eeh_harv_acc_add(&o->acc, t, &hs);
    /* force of the lever on the rail = -(row 0 of M a + C v + K q) */
    double F = 0;
    for (size_t k = 0; k < o->nr; k++) {
        size_t j = o->rj[k];
        double aj = j == 0 ? ap[0] : j == 1 ? ap[1] : a[j];
        F -= o->r0[0][k] * aj + o->r0[1][k] * o->vf[j] + o->r0[2][k] * o->qf[j];
    }
    if (t >= o->t0 - 1e-12 && t <= o->t1 + 1e-12) {
        double Fd = t > o->t_prev ? (F - o->F_prev) / (t - o->t_prev) : 0.0;
        o->Fd2 += Fd * Fd;
        o->F2 += F * F;
        o->v2 += (vp[0] - vp[1]) * (vp[0] - vp[1]);
        o->nF++;
    }
    o->F_prev = F;
    o->t_prev = t;
    if (o->tr) {
        eeh_trace *tr = o->tr;
        double *row = eeh_trace_append(tr);
        if (!row) {
            o->failed = 1;
            return 1;
        }
        double vals[OW_NCH_MAX] = {t,        qp[0],      vp[0],   hs.z_rel,  hs.v_rel,  hs.force,          hs.power,
                                   hs.current, hs.u_oc, hs.u_load, hs.moment, F, hs.moment_hinge, hs.v_store};
        for (int c = 0; c < OW_NCH_MAX; c++)
            if (o->col[c] >= 0) row[o->col[c]] = vals[c];
    }
    return 0;
}

static double sky(const eeh_model *m, const double *A, size_t i, size_t j)
{
    double *e = eeh_sky_at(&m->prof, (double *)A, i, j);
    return e ? *e : 0.0;
}

eeh_status eeh_oneway_run(const eeh_params *p, const eeh_trace *base, int k_eeh, double t_win0, double t_win1,
                          eeh_trace *tr, eeh_summary *s, double *F_rms, double *F_freq, eeh_error *err)
{
    if (!base || base->n_samples < 2)
        return eeh_fail(err, EEH_E_INPUT, "one-way lever run: no recorded rail motion to drive it");
    if (k_eeh < 0 || k_eeh >= EEH_MAX_EEH)
        return eeh_fail(err, EEH_E_INPUT, "one-way lever run: no harvester %d", k_eeh + 1);
    eeh_model *m = NULL;
    eeh_status st = eeh_attach_alone(p, &m, err); /* the EEH kind's model alone (model/attach.h) */
    if (st != EEH_OK) return st;
    const size_t n = m->n;
    drive d = {0};
    d.base = base;
    d.dt = p->dt;
    const char *zn[2] = {eeh_ch_name[EEH_CH_Z_RAIL][k_eeh], eeh_ch_name[EEH_CH_Z_SLAB][k_eeh]},
               *vn[2] = {eeh_ch_name[EEH_CH_V_RAIL][k_eeh], eeh_ch_name[EEH_CH_V_SLAB][k_eeh]},
               *an[2] = {eeh_ch_name[EEH_CH_A_RAIL][k_eeh], eeh_ch_name[EEH_CH_A_SLAB][k_eeh]};
    for (int k = 0; k < 2; k++) {
        d.cz[k] = eeh_trace_channel(base, zn[k]);
        d.cv[k] = eeh_trace_channel(base, vn[k]);
        d.ca[k] = eeh_trace_channel(base, an[k]);
        if (d.cz[k] < 0 || d.cv[k] < 0 || d.ca[k] < 0) d.cz[k] = d.cv[k] = d.ca[k] = -1;
    }
    size_t *rj = malloc(n * sizeof *rj), nr = 0;
    double *rows = calloc(3 * n, sizeof *rows), *q0 = calloc(n, sizeof *q0), *v0 = calloc(n, sizeof *v0), *Kf = NULL;
    double *qf = malloc(n * sizeof *qf), *vf = malloc(n * sizeof *vf);
    d.e = malloc(2 * n * sizeof *d.e);
    if (!rj || !rows || !q0 || !v0 || !qf || !vf || !d.e || d.cz[0] < 0) {
        st = d.cz[0] < 0 ? eeh_fail(err, EEH_E_INPUT, "one-way lever run: the drive run recorded no rail motion")
                         : eeh_fail(err, EEH_E_NOMEM, "out of memory");
        goto done;
    }
    /* keep the rail row, collect the couplings, then take DOFs 0 and 1 out */
    for (size_t j = 0; j < n; j++) {
        double mj = sky(m, m->M, 0, j), cj = sky(m, m->C, 0, j), kj = sky(m, m->K, 0, j);
        if (mj == 0 && cj == 0 && kj == 0) continue;
        rj[nr] = j;
        rows[nr] = mj;
        rows[n + nr] = cj;
        rows[2 * n + nr] = kj;
        nr++;
    }
    for (size_t j = 2; j < n; j++)
        for (int c = 0; c < 2; c++) {
            coupling e = {j, c, sky(m, m->M, (size_t)c, j), sky(m, m->C, (size_t)c, j), sky(m, m->K, (size_t)c, j)};
            if (e.m != 0 || e.c != 0 || e.k != 0) d.e[d.nc++] = e;
        }
    for (size_t c = 0; c < 2; c++)
        for (size_t j = 0; j < n; j++) {
            double *A[3] = {m->M, m->C, m->K};
            for (int k = 0; k < 3; k++) {
                double *x = eeh_sky_at(&m->prof, A[k], c, j);
                if (x) *x = 0.0;
            }
        }
    *eeh_sky_at(&m->prof, m->M, 0, 0) = 1.0;
    *eeh_sky_at(&m->prof, m->M, 1, 1) = 1.0;
    /* initial state: static under the recorded q_p(0), moving with it: the
     * static map is linear, so v0 is the same map applied to v_p(0) (the
     * quasi-static start of the drive run, model/static.c) */
    {
        double qp[2], vp[2], ap[2];
        prescribed(&d, 0.0, qp, vp, ap);
        Kf = malloc(m->prof.nnz * sizeof *Kf);
        if (!Kf) {
            st = eeh_fail(err, EEH_E_NOMEM, "out of memory");
            goto done;
        }
        memcpy(Kf, m->K, m->prof.nnz * sizeof *Kf);
        for (size_t j = 0; j < n; j++) {
            double *dj = eeh_sky_at(&m->prof, Kf, j, j);
            if (*dj == 0.0) *dj = 1.0; /* prescribed DOFs and the circuit charge */
        }
        for (size_t i = 0; i < d.nc; i++) {
            q0[d.e[i].row] -= d.e[i].k * qp[d.e[i].col];
            v0[d.e[i].row] -= d.e[i].k * vp[d.e[i].col];
        }
        if (eeh_sky_factor(&m->prof, Kf)) {
            st = eeh_fail(err, EEH_E_SOLVER, "one-way lever run: singular lever stiffness");
            goto done;
        }
        eeh_sky_solve(&m->prof, Kf, q0);
        eeh_sky_solve(&m->prof, Kf, v0);
        q0[0] = q0[1] = v0[0] = v0[1] = 0.0;
    }
    m->t_end = eeh_trace_at(base, base->n_samples - 1, 0);
    m->t_win0 = t_win0;
    m->t_win1 = t_win1;
    m->force = drive_force;
    m->force_ctx = &d;
    m->coil_motion = drive_coil;
    obs_ctx o = {.t_prev = -1.0, .m = m, .d = &d, .qf = qf, .vf = vf, .nr = nr, .rj = rj, .r0 = {rows, rows + n, rows + 2 * n}, .t0 = t_win0, .t1 = t_win1};
    eeh_harv_acc_init(&o.acc, t_win0, t_win1);
    eeh_harv_acc_device(&o.acc, &m->p);
    if (tr) {
        eeh_trace_destroy(tr);
        tr->n_channels = 0;
        for (int c = 0; c < OW_NCH_MAX; c++) {
            int on = c < OW_NCH || (c == OW_NCH ? o.acc.fatigue : o.acc.bridge);
            o.col[c] = on ? (int)tr->n_channels : -1;
            if (!on) continue;
            tr->names[tr->n_channels] = ow_names[c];
            tr->units[tr->n_channels++] = ow_units[c];
        }
        o.tr = tr;
    }
    eeh_observer obs = {&o, ow_sample};
    m->store_v = o.store_v;
    size_t steps = 0;
    double P0[1] = {0};
    /* eeh.oneway_method: the fast exact path (sim/oneway_fast.c) where it
     * applies, else time stepping */
    const char *why = NULL;
    int fast = p->oneway_method != EEH_OW_TIME && eeh_oneway_fast_applies(p, &why);
    if (p->oneway_method == EEH_OW_FAST && !fast)
        st = eeh_fail(err, EEH_E_INPUT, "key 'eeh.oneway_method' = fast: does not apply here (%s); allowed: auto, time",
                      why);
    else
        st = fast ? eeh_oneway_fast_run(m, q0, v0, &obs, &steps, err) : eeh_newmark_run(m, q0, v0, P0, &obs, &steps, err);
    if (st == EEH_OK && o.failed) st = eeh_fail(err, EEH_E_NOMEM, "out of memory recording the trace");
    if (st == EEH_OK) {
        eeh_harv_acc_finish(&o.acc, p, s);
        double nn = o.nF ? (double)o.nF : NAN;
        s->ref_vel_rms = sqrt(o.v2 / nn);
        *F_rms = sqrt(o.F2 / nn);
        *F_freq = o.F2 > 0 ? sqrt(o.Fd2 / o.F2) : 0.0;
        s->steps = (double)steps;
    }
    eeh_harv_acc_free(&o.acc);
done:
    free(rj);
    free(rows);
    free(q0);
    free(v0);
    free(Kf);
    free(qf);
    free(vf);
    free(d.e);
    eeh_model_destroy(m);
    return st;
}

double eeh_oneway_error(const eeh_params *p, double F_rms, double F_freq, double rail_vel_rms)
{
    double w = F_freq > 0 ? F_freq : 1.0;
    eeh_support sup;
    eeh_support_get(p, &sup);
    double flex = eeh_support_flexibility(&sup);
    double kf = 1.0 / (flex * p->spacing), cf = sup.c[0] / p->spacing;
    double complex kap = (kf + I * w * cf - p->rail_mass * w * w) / (4.0 * p->rail_EI);
    double lam = cabs(cpow(kap, 0.25));
    double Z = 8.0 * p->rail_EI * lam * lam * lam / w;
    return 2.0 * F_rms / (Z * rail_vel_rms);
}

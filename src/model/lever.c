/* lever.c: the EEH in the assembled system: the harvester directly on the
 * rail (the PAF reference, eeh.mount = rail) and the elastic lever
 * (eeh.mount = lever; paper Eq. 11-13 as read in model-notes.md), with the
 * electromagnetic transducer (Eq. 6-10, 14-15) as a damper C_l or, with a
 * coil inductance, as a circuit whose charge is a state (Eq. 7).
 *
 * The circuit: L I' + (R_i + R_l) I = B l v_rel with I = c' (c = charge),
 * and the force B l I opposing v_rel on the magnet (reaction on the coil).
 * Writing the circuit row times -1 keeps the system symmetric:
 *     M(c,c) = -L,  C(c,c) = -(R_i + R_l),  C(tip,c) = C(c,tip) = +B l,
 *     C(coil,c) = C(c,coil) = -B l.
 * The effective Newmark matrix is then quasi-definite, which LDL^T without
 * pivoting factors in any order. Power balance (tests/model/test_lever.c):
 * d/dt(mechanical energy + L I^2 / 2) + R I^2 + structural loss = work in. */
#include "model/lapack.h"
#include "model/lever.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "model/assembler.h"
#include "model/model.h"

#define PI 3.14159265358979323846

double eeh_harvester_Cl(const eeh_params *p)
{
    if (p->Bl > 0) return p->Bl * p->Bl / (p->R_internal + p->R_load);
    return p->Cl;
}

double eeh_harvester_Bl(const eeh_params *p)
{
    if (p->Bl > 0) return p->Bl;
    return sqrt(p->Cl * (p->R_internal + p->R_load));
}

static int has_charge(const eeh_params *p) { return p->Bl > 0 && p->inductance > 0; }

void eeh_lever_section(const eeh_params *p, double *EI, double *mu, double *W)
{
    if (p->lever_E > 0) {
        double b = p->lever_width, h = p->lever_height;
        *EI = p->lever_E * b * h * h * h / 12.0;
        *mu = p->lever_density * b * h;
        *W = b * h * h / 6.0;
    } else {
        *EI = p->lever_EI;
        *mu = p->lever_mass;
        *W = p->lever_section_modulus > 0 ? p->lever_section_modulus : NAN;
    }
}

/* the lever's device features (the rail harvester has none: the PAF
 * reference is the harvester on the undisturbed rail, without stops,
 * resistive) */
static unsigned lever_features(const eeh_params *p)
{
    return (p->lever_E > 0 || p->lever_section_modulus > 0 ? EEH_ATT_STRESS : 0u) |
           (p->stroke_limit > 0 ? EEH_ATT_STOPS : 0u) |
           (p->circuit == EEH_CIRCUIT_BRIDGE && has_charge(p) ? EEH_ATT_BRIDGE : 0u);
}

int eeh_lever_has_stress(const eeh_params *p) { return (eeh_attach_features(p) & EEH_ATT_STRESS) != 0; }

static int has_stops(const eeh_params *p) { return (eeh_attach_features(p) & EEH_ATT_STOPS) != 0; }

int eeh_lever_has_bridge(const eeh_params *p) { return (eeh_attach_features(p) & EEH_ATT_BRIDGE) != 0; }

int eeh_lever_is_linear(const eeh_params *p) { return !has_stops(p) && !eeh_lever_has_bridge(p); }

int eeh_stop_contact(const eeh_params *p, double z) { return has_stops(p) && fabs(z) > p->stroke_limit; }

double eeh_stop_force(const eeh_params *p, double z, double v)
{
    double g = p->stroke_limit;
    if (!has_stops(p)) return 0.0;
    if (z > g) return fmin(-(p->stop_k * (z - g) + p->stop_c * v), 0.0);
    if (z < -g) return fmax(-(p->stop_k * (z + g) + p->stop_c * v), 0.0);
    return 0.0;
}

/* ---- layout (see lever.h) ---- */

typedef struct layout {
    int N, nb;      /* elements; elements on the near arm */
    double hb, ha;  /* m, element lengths on the near and far arm */
    int kc;         /* 1: own near-end translation (connection spring) */
} layout;

static void get_layout(const eeh_params *p, layout *ly)
{
    double lb = p->lever_lb, la = p->lever_ratio * p->lever_lb;
    int N = p->lever_elements;
    int nb = (int)lround(N * lb / (lb + la));
    if (nb < 2) nb = 2;
    if (nb > N - 1) nb = N - 1;
    ly->N = N;
    ly->nb = nb;
    ly->hb = lb / nb;
    ly->ha = la / (N - nb);
    ly->kc = p->lever_k_conn > 0;
}

/* offset of node i's first own DOF from first_dof (i >= 1) */
static size_t node_off(const layout *ly, int i)
{
    return (size_t)(ly->kc + 1 + 2 * (i - 1) - (i > ly->nb ? 1 : 0));
}

static size_t node_w(const eeh_attachment *at, const layout *ly, int i)
{
    size_t base = at->first_dof;
    if (i == 0) return ly->kc ? base : at->rail_dof;
    if (i == ly->nb) return at->base_dof;
    return base + node_off(ly, i);
}

static size_t node_t(const eeh_attachment *at, const layout *ly, int i)
{
    size_t base = at->first_dof;
    if (i == 0) return base + (size_t)ly->kc;
    if (i == ly->nb) return base + node_off(ly, i);
    return base + node_off(ly, i) + 1;
}

static size_t rail_ndof(const eeh_params *p) { return has_charge(p) ? 1 : 0; }

static size_t lever_ndof(const eeh_params *p)
{
    layout ly;
    get_layout(p, &ly);
    return (size_t)(2 * ly.N + ly.kc) + rail_ndof(p);
}

/* ---- the harvester: between the magnet (tip_dof) and the coil (base_dof) ---- */

static void place_harvester(eeh_attachment *at, const eeh_params *p, size_t tip, size_t charge)
{
    at->tip_dof = tip;
    at->charge_dof = has_charge(p) ? charge : EEH_NONE;
    at->Cl = eeh_harvester_Cl(p);
}

/* the transducer, and the suspension spring harvester.k beside it (k = 0
 * adds nothing) */
static void stamp_harvester(const eeh_attachment *at, const eeh_params *p, eeh_asm *a)
{
    if (p->harvester_k > 0) {
        size_t d[2] = {at->tip_dof, at->base_dof};
        double g[2] = {1.0, -1.0};
        eeh_asm_link(a, EEH_ASM_K, d, g, 2, p->harvester_k);
    }
    if (at->charge_dof != EEH_NONE) {
        size_t c[1] = {at->charge_dof};
        double one[1] = {1.0};
        eeh_asm_link(a, EEH_ASM_M, c, one, 1, -p->inductance);
        /* with the bridge the loop is the coil alone; the diodes and the
         * storage act through the integrator (solve/newmark.c) */
        eeh_asm_link(a, EEH_ASM_C, c, one, 1, -(p->R_internal + (eeh_lever_has_bridge(p) ? 0.0 : p->R_load)));
        eeh_asm_offdiag(a, EEH_ASM_C, at->tip_dof, at->charge_dof, p->Bl);
        eeh_asm_offdiag(a, EEH_ASM_C, at->base_dof, at->charge_dof, -p->Bl);
        return;
    }
    size_t d[2] = {at->tip_dof, at->base_dof};
    double g[2] = {1.0, -1.0};
    eeh_asm_link(a, EEH_ASM_C, d, g, 2, at->Cl);
}

/* ---- the harvester directly on the rail (eeh.mount = rail) ---- */

/* coil fixed to the seat's base (or ground), magnet moving with the rail */
static eeh_status rail_place(eeh_attachment *at, const eeh_model *m, eeh_error *err)
{
    (void)err;
    place_harvester(at, &m->p, at->rail_dof, at->first_dof);
    at->eta = 0.0;
    return EEH_OK;
}

static void rail_stamp(const eeh_attachment *at, const eeh_model *m, eeh_asm *a) { stamp_harvester(at, &m->p, a); }

/* ---- the lever (eeh.mount = lever) ---- */

static eeh_status lever_place(eeh_attachment *at, const eeh_model *m, eeh_error *err)
{
    const eeh_params *p = &m->p;
    layout ly;
    get_layout(p, &ly);
    place_harvester(at, p, node_w(at, &ly, ly.N), at->first_dof + (size_t)(2 * ly.N + ly.kc));
    /* stiffness-proportional damping C = eta_c K with eta_c = loss / w_1:
     * damping ratio loss / 2 at the first lever mode */
    at->eta = 0.0;
    if (p->lever_loss > 0) {
        /* every lever of an array is the same one (m->p): its first mode
         * solved once, for the first placed, and shared (the eigen-solve
         * is the dearest part of placing a lever) */
        if (at > m->att && at < m->att + m->n_att)
            for (const eeh_attachment *b = m->att; b < at; b++)
                if (b->ops == at->ops) {
                    at->eta = b->eta;
                    return EEH_OK;
                }
        double f1;
        eeh_status st = eeh_lever_freqs(p, &f1, 1, err);
        if (st != EEH_OK) return st;
        at->eta = p->lever_loss / (2 * PI * f1);
    }
    return EEH_OK;
}

static void lever_stamp(const eeh_attachment *at, const eeh_model *m, eeh_asm *a)
{
    const eeh_params *p = &m->p;
    layout ly;
    get_layout(p, &ly);
    double EI, mu, W;
    eeh_lever_section(p, &EI, &mu, &W);
    for (int e = 0; e < ly.N; e++) {
        size_t d[4] = {node_w(at, &ly, e), node_t(at, &ly, e), node_w(at, &ly, e + 1), node_t(at, &ly, e + 1)};
        eeh_asm_beam(a, d, e < ly.nb ? ly.hb : ly.ha, EI, mu, at->eta);
    }
    if (p->lever_tip_mass > 0) eeh_asm_mass(a, at->tip_dof, p->lever_tip_mass);
    if (ly.kc) eeh_asm_spring(a, at->rail_dof, node_w(at, &ly, 0), p->lever_k_conn, 0.0);
    stamp_harvester(at, p, a);
}

/* ---- harvester channels ---- */

static double rel(const double *x, size_t a, size_t b) { return x[a] - (b == EEH_NONE ? 0.0 : x[b]); }
static double at_or0(const double *x, size_t i) { return i == EEH_NONE ? 0.0 : x[i]; }

/* the transducer's channels (bridge: the lever EEH's coil feeds a diode
 * bridge); the moments NAN */
static void transducer_sample(const eeh_attachment *at, const eeh_params *p, const double *q, const double *v, int bridge,
                              eeh_harv_sample *hs)
{
    double R = p->R_internal + p->R_load, Bl = eeh_harvester_Bl(p);
    hs->z_rel = rel(q, at->tip_dof, at->base_dof);
    hs->v_rel = rel(v, at->tip_dof, at->base_dof);
    hs->v_store = NAN;
    if (at->charge_dof != EEH_NONE) {
        hs->current = v[at->charge_dof];
        hs->force = -Bl * hs->current;
        hs->power = R * hs->current * hs->current;
        if (bridge) {
            hs->power = Bl * rel(v, at->tip_dof, at->base_dof) * hs->current;
            hs->u_oc = Bl * rel(v, at->tip_dof, at->base_dof);
            hs->u_load = NAN;
        }
    } else {
        hs->current = Bl * hs->v_rel / R;
        hs->force = -at->Cl * hs->v_rel;
        hs->power = at->Cl * hs->v_rel * hs->v_rel;
    }
    if (!bridge) {
        hs->u_oc = Bl * hs->v_rel;
        hs->u_load = p->R_load * hs->current;
    }
    hs->moment = hs->moment_hinge = NAN;
}

static void rail_sample(const eeh_attachment *at, const eeh_model *m, const double *q, const double *v,
                        eeh_harv_sample *hs)
{
    transducer_sample(at, &m->p, q, v, 0, hs);
}

static void lever_sample(const eeh_attachment *at, const eeh_model *m, const double *q, const double *v,
                         eeh_harv_sample *hs)
{
    const eeh_params *p = &m->p;
    transducer_sample(at, p, q, v, eeh_lever_has_bridge(p), hs);
    /* only a section modulus turns the moment into a stress; skipping it
     * otherwise keeps the one-way step cheap */
    if (!eeh_lever_has_stress(p)) return;
    /* moment EI w'' at both ends of every element (Hermite curvature) */
    layout ly;
    get_layout(p, &ly);
    double EI, mu, W;
    eeh_lever_section(p, &EI, &mu, &W);
    double mmax = 0.0;
    for (int e = 0; e < ly.N; e++) {
        double h = e < ly.nb ? ly.hb : ly.ha;
        double w1 = at_or0(q, node_w(at, &ly, e)), t1 = q[node_t(at, &ly, e)];
        double w2 = at_or0(q, node_w(at, &ly, e + 1)), t2 = q[node_t(at, &ly, e + 1)];
        double a = 6.0 * (w2 - w1) / (h * h);
        double k0 = a - (4.0 * t1 + 2.0 * t2) / h, k1 = -a + (2.0 * t1 + 4.0 * t2) / h;
        double mk = fmax(fabs(k0), fabs(k1)) * EI;
        if (mk > mmax) mmax = mk;
        /* at the hinge node the mean of its two elements' end values */
        if (e == ly.nb - 1) hs->moment_hinge = 0.5 * EI * k1;
        if (e == ly.nb) hs->moment_hinge += 0.5 * EI * k0;
    }
    hs->moment = mmax;
}

void eeh_harvester_sample(const eeh_model *m, const eeh_attachment *at, const double *q, const double *v,
                          eeh_harv_sample *hs)
{
    at->ops->sample(at, m, q, v, hs);
}

/* ---- the kinds ---- */

static double lever_paf_rigid(const eeh_params *p) { return p->lever_ratio * p->lever_ratio; }

static const eeh_attach_modes lever_modes = {
    .label = "lever mode",
    .note = "near end pinned on the rail, hinge pinned, far end free with tip mass",
    .freqs = eeh_lever_freqs,
    .mode1 = eeh_lever_mode1,
};

const eeh_attach_ops eeh_rail_harvester_ops = {
    .kind = "rail harvester",
    .ndof = rail_ndof,
    .place = rail_place,
    .stamp = rail_stamp,
    .sample = rail_sample,
    .run_name = "rail harvester run",
    .reference = NULL, /* its own: paf = 1 */
};

const eeh_attach_ops eeh_lever_ops = {
    .kind = "lever EEH",
    .ndof = lever_ndof,
    .place = lever_place,
    .stamp = lever_stamp,
    .sample = lever_sample,
    .run_name = "lever run",
    .reference = &eeh_rail_harvester_ops, /* the same harvester, same C_l, on the rail */
    .features = lever_features,
    .modes = &lever_modes,
    .paf_rigid = lever_paf_rigid,
    .alone = eeh_lever_model_create,
};

/* ---- the lever alone ---- */

static void stamp_lever_alone(const void *ctx, eeh_asm *a)
{
    const eeh_model *m = ctx;
    m->att[0].ops->stamp(&m->att[0], m, a);
}

eeh_status eeh_lever_model_create(const eeh_params *p, eeh_model **out, eeh_error *err)
{
    *out = NULL;
    eeh_model *m = calloc(1, sizeof *m);
    if (!m) return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    m->p = *p;
    m->p.run_kind = EEH_RUN_TRACK;
    eeh_attach_set_kind(&m->p, &eeh_lever_ops);
    m->body_dof = m->obs_seat = EEH_NONE;
    m->n_nodes = 1;
    m->obs_node = 0;
    m->speed = p->speed;
    m->node_x = calloc(1, sizeof *m->node_x);
    m->node_dof = calloc(1, sizeof *m->node_dof);
    m->att = calloc(1, sizeof *m->att);
    eeh_status st = EEH_OK;
    if (!m->node_x || !m->node_dof || !m->att) {
        st = eeh_fail(err, EEH_E_NOMEM, "out of memory");
        goto fail;
    }
    /* DOF 0 the rail, 1 the hinge (and coil), the lever's own from 2 */
    eeh_attachment *at = &m->att[0];
    m->n_att = 1;
    at->ops = &eeh_lever_ops;
    at->node = 0;
    at->seat = EEH_NONE;
    at->rail_dof = 0;
    at->base_dof = 1;
    at->first_dof = 2;
    at->ndof = at->ops->ndof(&m->p);
    m->n = 2 + at->ndof;
    if ((st = at->ops->place(at, m, err)) != EEH_OK) goto fail;
    st = eeh_assemble(m->n, stamp_lever_alone, m, &m->prof, &m->M, &m->C, &m->K, &m->f0, err);
    if (st != EEH_OK) goto fail;
    *out = m;
    return EEH_OK;
fail:
    eeh_model_destroy(m);
    return st;
}

/* The lever alone's dense M, C, K (column-major, n x n) over its free DOFs
 * (all but the rail, 0, and the hinge, 1) and the far end's index among
 * them. Caller frees the three. */
static eeh_status lever_dense(const eeh_params *q, int *n_out, double **M, double **C, double **K, int *tip,
                              eeh_error *err)
{
    *M = *C = *K = NULL;
    eeh_model *m = NULL;
    eeh_status st = eeh_lever_model_create(q, &m, err);
    if (st != EEH_OK) return st;
    int n = (int)m->n - 2;
    size_t nn = (size_t)n * (size_t)n;
    *M = calloc(nn, sizeof **M), *C = calloc(nn, sizeof **C), *K = calloc(nn, sizeof **K);
    if (!*M || !*C || !*K) {
        free(*M), free(*C), free(*K);
        *M = *C = *K = NULL;
        eeh_model_destroy(m);
        return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    }
    double *src[3] = {m->M, m->C, m->K}, *dst[3] = {*M, *C, *K};
    for (int t = 0; t < 3; t++)
        for (int j = 0; j < n; j++)
            for (int i = 0; i <= j; i++) {
                double *x = eeh_sky_at(&m->prof, src[t], (size_t)i + 2, (size_t)j + 2);
                dst[t][(size_t)j * (size_t)n + (size_t)i] = dst[t][(size_t)i * (size_t)n + (size_t)j] = x ? *x : 0.0;
            }
    *n_out = n;
    *tip = (int)m->att[0].tip_dof - 2;
    eeh_model_destroy(m);
    return EEH_OK;
}

/* Undamped frequencies of q (loss and inductance taken out by the caller):
 * w[0..n-1] = omega^2 ascending (caller frees). */
static eeh_status lever_undamped(const eeh_params *q, double **w_out, int *n_out, eeh_error *err)
{
    *w_out = NULL;
    int n, tip;
    double *M, *C, *K;
    eeh_status st = lever_dense(q, &n, &M, &C, &K, &tip, err);
    if (st != EEH_OK) return st;
    double *w = malloc((size_t)n * sizeof *w);
    int lwork = 8 * n + 8;
    double *work = malloc((size_t)lwork * sizeof *work);
    if (!w || !work) {
        st = eeh_fail(err, EEH_E_NOMEM, "out of memory");
        goto done;
    }
    int itype = 1, info = 0;
    dsygv_(&itype, "N", "U", &n, K, &n, M, &n, w, work, &lwork, &info, 1, 1);
    if (info != 0) {
        st = eeh_fail(err, EEH_E_SOLVER, "lever eigenproblem: LAPACK dsygv info = %d (check lever.EI, lever.mass)", info);
        goto done;
    }
    *w_out = w;
    *n_out = n;
    w = NULL;
done:
    free(w);
    free(work);
    free(M);
    free(C);
    free(K);
    return st;
}

eeh_status eeh_lever_freqs(const eeh_params *p, double *f, int nf, eeh_error *err)
{
    for (int i = 0; i < nf; i++) f[i] = NAN;
    eeh_params q = *p;
    q.lever_loss = 0.0; /* undamped; and no recursion through the damping */
    q.inductance = 0.0; /* no circuit DOF */
    double *w;
    int n = 0;
    eeh_status st = lever_undamped(&q, &w, &n, err);
    if (st != EEH_OK) return st;
    for (int i = 0; i < nf && i < n; i++) f[i] = sqrt(fmax(w[i], 0.0)) / (2 * PI);
    free(w);
    return EEH_OK;
}

/* Solve A x = b in place (complex, column-major n x n, A destroyed) by
 * Gaussian elimination with partial pivoting; 0, or -1 for an exactly
 * singular A. */
static int csolve(int n, double complex *A, double complex *b)
{
    for (int c = 0; c < n; c++) {
        int piv = c;
        for (int r = c + 1; r < n; r++)
            if (cabs(A[r + (size_t)c * n]) > cabs(A[piv + (size_t)c * n])) piv = r;
        if (A[piv + (size_t)c * n] == 0) return -1;
        if (piv != c) {
            for (int k = c; k < n; k++) {
                double complex t = A[c + (size_t)k * n];
                A[c + (size_t)k * n] = A[piv + (size_t)k * n];
                A[piv + (size_t)k * n] = t;
            }
            double complex t = b[c];
            b[c] = b[piv];
            b[piv] = t;
        }
        double complex inv = 1.0 / A[c + (size_t)c * n];
        for (int r = c + 1; r < n; r++) {
            double complex f = A[r + (size_t)c * n] * inv;
            if (f == 0) continue;
            for (int k = c + 1; k < n; k++) A[r + (size_t)k * n] -= f * A[c + (size_t)k * n];
            b[r] -= f * b[c];
        }
    }
    for (int r = n - 1; r >= 0; r--) {
        double complex t = b[r];
        for (int k = r + 1; k < n; k++) t -= A[r + (size_t)k * n] * b[k];
        b[r] = t / A[r + (size_t)r * n];
    }
    return 0;
}

/* x^T A y (unconjugated; A real column-major n x n) */
static double complex cform(int n, const double *A, const double complex *x, const double complex *y)
{
    double complex s = 0;
    for (int j = 0; j < n; j++) {
        double complex t = 0;
        for (int i = 0; i < n; i++) t += A[i + (size_t)j * n] * x[i];
        s += t * y[j];
    }
    return s;
}

/* The first undamped mode phi (n entries, the circuit's charge 0) of the
 * mechanical block (the first nm DOFs) by inverse iteration shifted just
 * below w1^2 (known): K - sigma M factored once (LU, partial pivoting),
 * each iteration shrinks the other modes by (w1^2 - sigma) / (w_k^2 - sigma)
 * <= 1e-3 w1^2 / (w2^2 - w1^2): 6 iterations are rounding. */
static int undamped_mode(int n, int nm, const double *M, const double *K, double w1, double *phi)
{
    double *A = malloc((size_t)nm * (size_t)nm * sizeof *A), *y = malloc((size_t)nm * sizeof *y);
    int *piv = malloc((size_t)nm * sizeof *piv);
    if (!A || !y || !piv) {
        free(A), free(y), free(piv);
        return -1;
    }
    double sigma = w1 * w1 * (1.0 - 1e-3);
    for (int j = 0; j < nm; j++)
        for (int i = 0; i < nm; i++) A[i + (size_t)j * nm] = K[i + (size_t)j * n] - sigma * M[i + (size_t)j * n];
    int sing = 0;
    for (int c = 0; c < nm && !sing; c++) { /* LU in place, row swaps in piv */
        int p = c;
        for (int r = c + 1; r < nm; r++)
            if (fabs(A[r + (size_t)c * nm]) > fabs(A[p + (size_t)c * nm])) p = r;
        piv[c] = p;
        if (A[p + (size_t)c * nm] == 0) {
            sing = 1;
            break;
        }
        if (p != c)
            for (int k = 0; k < nm; k++) {
                double t = A[c + (size_t)k * nm];
                A[c + (size_t)k * nm] = A[p + (size_t)k * nm];
                A[p + (size_t)k * nm] = t;
            }
        double inv = 1.0 / A[c + (size_t)c * nm];
        for (int r = c + 1; r < nm; r++) {
            double f = A[r + (size_t)c * nm] *= inv;
            for (int k = c + 1; k < nm; k++) A[r + (size_t)k * nm] -= f * A[c + (size_t)k * nm];
        }
    }
    for (int i = 0; i < n; i++) phi[i] = i < nm ? 1.0 : 0.0;
    for (int it = 0; it < 6 && !sing; it++) {
        for (int i = 0; i < nm; i++) {
            double m = 0;
            for (int j = 0; j < nm; j++) m += M[i + (size_t)j * n] * phi[j];
            y[i] = m;
        }
        for (int c = 0; c < nm; c++) { /* the row swaps (whole rows were swapped, L included), in order */
            double t = y[c];
            y[c] = y[piv[c]];
            y[piv[c]] = t;
        }
        for (int c = 0; c < nm; c++) /* then L (unit diagonal) */
            for (int r = c + 1; r < nm; r++) y[r] -= A[r + (size_t)c * nm] * y[c];
        for (int r = nm - 1; r >= 0; r--) { /* back: U */
            double t = y[r];
            for (int k = r + 1; k < nm; k++) t -= A[r + (size_t)k * nm] * y[k];
            y[r] = t / A[r + (size_t)r * nm];
        }
        double big = 0;
        for (int i = 0; i < nm; i++) big = fabs(y[i]) > fabs(big) ? y[i] : big;
        for (int i = 0; i < nm; i++) phi[i] = y[i] / big;
    }
    /* mass-normalise */
    double mm = 0;
    for (int j = 0; j < nm; j++) {
        double r = 0;
        for (int i = 0; i < nm; i++) r += M[i + (size_t)j * n] * phi[i];
        mm += r * phi[j];
    }
    for (int i = 0; i < nm; i++) phi[i] /= sqrt(mm);
    free(A);
    free(y);
    free(piv);
    return 0;
}

/* The damped mode continued from the undamped (phi, i w1): Rayleigh-
 * functional iteration on T(lam) = lam^2 M + lam C + K (real symmetric, so
 * x^T T(lam) x = 0 is the functional): lam the root of
 * (x^T M x) lam^2 + (x^T C x) lam + x^T K x nearest the last, then
 * x <- T(lam)^-1 (2 lam M + C) x. 1 when it converged (to 1e-12 of |lam|). */
static int damped_pair(int n, const double *M, const double *C, const double *K, const double *phi, double w1,
                       double complex *lam_out)
{
    double complex *x = malloc((size_t)n * sizeof *x), *T = malloc((size_t)n * (size_t)n * sizeof *T);
    if (!x || !T) {
        free(x), free(T);
        return 0;
    }
    for (int i = 0; i < n; i++) x[i] = phi[i];
    double complex lam = I * w1;
    int ok = 0;
    for (int it = 0; it < 40; it++) {
        double complex a = cform(n, M, x, x), b = cform(n, C, x, x), c = cform(n, K, x, x);
        double complex d = csqrt(b * b - 4.0 * a * c), r1 = (-b + d) / (2.0 * a), r2 = (-b - d) / (2.0 * a);
        double complex nl = cabs(r1 - lam) <= cabs(r2 - lam) ? r1 : r2;
        int conv = cabs(nl - lam) <= 1e-12 * cabs(nl);
        lam = nl;
        if (conv) {
            ok = 1;
            break;
        }
        for (int j = 0; j < n; j++)
            for (int i = 0; i < n; i++) {
                size_t k = (size_t)i + (size_t)j * n;
                T[k] = lam * lam * M[k] + lam * C[k] + K[k];
            }
        double complex *y = x; /* rhs (2 lam M + C) x, into a fresh vector */
        double complex *rhs = malloc((size_t)n * sizeof *rhs);
        if (!rhs) break;
        for (int i = 0; i < n; i++) {
            double complex t = 0;
            for (int j = 0; j < n; j++) t += (2.0 * lam * M[i + (size_t)j * n] + C[i + (size_t)j * n]) * y[j];
            rhs[i] = t;
        }
        int sing = csolve(n, T, rhs);
        if (!sing) {
            double big = 0;
            for (int i = 0; i < n; i++) big = fmax(big, cabs(rhs[i]));
            for (int i = 0; i < n; i++) x[i] = rhs[i] / big;
        }
        free(rhs);
        if (sing) { /* T(lam) exactly singular: lam is an eigenvalue */
            ok = 1;
            break;
        }
    }
    free(x);
    free(T);
    *lam_out = lam;
    return ok;
}

/* Every eigenvalue of the state matrix [0 I; -M^-1 K  -M^-1 C] (LAPACK
 * dgeev): the oscillating pair (Im lambda > 0) of least |lambda| into
 * *lam (NAN if none). */
static eeh_status state_eigen(int n, double *M, const double *C, const double *K, double complex *lam, eeh_error *err)
{
    int n2 = 2 * n, nrhs = 2 * n, lwork = 8 * n2 + 8, info = 0;
    size_t N2 = (size_t)n2;
    double *A = calloc(N2 * N2, sizeof *A), *B = malloc((size_t)n * N2 * sizeof *B);
    double *wr = malloc(N2 * sizeof *wr), *wi = malloc(N2 * sizeof *wi), *work = malloc((size_t)lwork * sizeof *work);
    int *ipiv = malloc((size_t)n * sizeof *ipiv);
    eeh_status st = EEH_OK;
    *lam = NAN;
    if (!A || !B || !wr || !wi || !work || !ipiv) {
        st = eeh_fail(err, EEH_E_NOMEM, "out of memory");
        goto done;
    }
    memcpy(B, K, (size_t)n * (size_t)n * sizeof *B);
    memcpy(B + (size_t)n * (size_t)n, C, (size_t)n * (size_t)n * sizeof *B);
    dgesv_(&n, &nrhs, M, &n, ipiv, B, &n, &info);
    if (info != 0) {
        st = eeh_fail(err, EEH_E_SOLVER, "damped lever mode: singular lever mass matrix (dgesv info = %d)", info);
        goto done;
    }
    for (int j = 0; j < n; j++) {
        A[((size_t)n + (size_t)j) * N2 + (size_t)j] = 1.0; /* dq/dt = v */
        for (int i = 0; i < n; i++) {
            A[(size_t)j * N2 + (size_t)n + (size_t)i] = -B[(size_t)j * (size_t)n + (size_t)i];
            A[((size_t)n + (size_t)j) * N2 + (size_t)n + (size_t)i] = -B[((size_t)n + (size_t)j) * (size_t)n + (size_t)i];
        }
    }
    int one = 1;
    dgeev_("N", "N", &n2, A, &n2, wr, wi, NULL, &one, NULL, &one, work, &lwork, &info, 1, 1);
    if (info != 0) {
        st = eeh_fail(err, EEH_E_SOLVER, "damped lever mode: LAPACK dgeev info = %d", info);
        goto done;
    }
    double best = INFINITY;
    for (int i = 0; i < n2; i++) {
        double r = hypot(wr[i], wi[i]);
        if (wi[i] > 1e-9 * r && r < best) best = r, *lam = wr[i] + I * wi[i];
    }
done:
    free(A);
    free(B);
    free(wr);
    free(wi);
    free(work);
    free(ipiv);
    return st;
}

eeh_status eeh_lever_mode1(const eeh_params *p, eeh_lever_mode *lm, eeh_error *err)
{
    lm->f1 = lm->modal_mass = lm->fn = lm->zeta = NAN;
    /* f1 from the values-only solve, so it is eeh_lever_freqs' bit for bit */
    eeh_status st = eeh_lever_freqs(p, &lm->f1, 1, err);
    if (st != EEH_OK) return st;
    /* the damped lever (p itself: harvester, loss factor, circuit) */
    int n, tip;
    double *M, *C, *K;
    if ((st = lever_dense(p, &n, &M, &C, &K, &tip, err)) != EEH_OK) return st;
    int nm = n - (has_charge(p) ? 1 : 0); /* the charge is the last DOF */
    double w1 = 2 * PI * lm->f1, *phi = malloc((size_t)n * sizeof *phi);
    if (!phi || undamped_mode(n, nm, M, K, w1, phi)) {
        st = eeh_fail(err, EEH_E_NOMEM, "out of memory");
        goto done;
    }
    lm->modal_mass = 1.0 / (phi[tip] * phi[tip]);
    /* the damped mode continued from the first undamped one; where that is
     * not an oscillating pair (overdamped: the far end held by the damper),
     * the least-|lambda| oscillating eigenvalue of the state matrix */
    double complex lam;
    if (!damped_pair(n, M, C, K, phi, w1, &lam) || !(cimag(lam) > 1e-9 * cabs(lam)))
        st = state_eigen(n, M, C, K, &lam, err);
    if (st == EEH_OK && !isnan(creal(lam))) {
        lm->fn = cabs(lam) / (2 * PI);
        lm->zeta = -creal(lam) / cabs(lam);
    }
done:
    free(phi);
    free(M);
    free(C);
    free(K);
    return st;
}

/* modes.c: the frequencies of `eeh modes` (see eeh/modes.h for what each
 * one is and how it is obtained).
 *
 * Vehicle: the 10 x 10 vehicle block of the ASSEMBLED model's M and K (the
 * vehicle DOFs are numbered last: wheels 1-4, bogie 1 (z, pitch), bogie 2
 * (z, pitch), body (z, pitch); model/assemble.c), plus k_h on each wheel's
 * diagonal (the contact spring to rigid ground), so the frequencies are
 * those of the matrices the integrators use. Track: closed forms per rail
 * seat, and a static solve of the model for the point stiffness. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "eeh/modes.h"
#include "model/lapack.h"
#include "model/model.h"

#define PI 3.14159265358979323846
#define VEH_MAX 10

const char *eeh_mode_group_name(int group)
{
    static const char *const names[EEH_MODE_GROUPS] = {"vehicle", "track", "excitation", "lever"};
    return group >= 0 && group < EEH_MODE_GROUPS ? names[group] : "?";
}

static eeh_mode_entry *add(eeh_modes_report *r, int group, double f, const char *label, const char *note)
{
    if (r->n >= EEH_MODES_MAX) return NULL; /* cannot happen: at most 10 + 4 + 8 + 3 entries */
    eeh_mode_entry *e = &r->e[r->n++];
    e->group = group;
    e->f = f;
    snprintf(e->label, sizeof e->label, "%s", label);
    snprintf(e->note, sizeof e->note, "%s", note);
    return e;
}

/* Generalised eigenproblem K x = w^2 M x of order n <= VEH_MAX (dense,
 * column-major, upper triangle used): f[] in Hz ascending, and the
 * M-orthonormal vectors in x (column j = mode j) when x != NULL. */
static eeh_status eig(int n, const double *K, const double *M, double *f, double *x, eeh_error *err)
{
    double A[VEH_MAX * VEH_MAX], B[VEH_MAX * VEH_MAX], w[VEH_MAX], work[8 * VEH_MAX + 8];
    int lwork = 8 * VEH_MAX + 8, itype = 1, info = 0;
    memcpy(A, K, (size_t)(n * n) * sizeof *A);
    memcpy(B, M, (size_t)(n * n) * sizeof *B);
    dsygv_(&itype, x ? "V" : "N", "U", &n, A, &n, B, &n, w, work, &lwork, &info, 1, 1);
    if (info != 0) return eeh_fail(err, EEH_E_SOLVER, "modes: LAPACK dsygv info = %d (order %d)", info, n);
    for (int i = 0; i < n; i++) f[i] = sqrt(fmax(w[i], 0.0)) / (2 * PI);
    if (x) memcpy(x, A, (size_t)(n * n) * sizeof *A);
    return EEH_OK;
}

/* Chain of n masses: spring k[i] joins mass i to mass i + 1, k[n-1] joins
 * the last one to ground. Dense M, K for eig(). */
static void chain(int n, const double *mass, const double *k, double *K, double *M)
{
    memset(K, 0, (size_t)(n * n) * sizeof *K);
    memset(M, 0, (size_t)(n * n) * sizeof *M);
    for (int i = 0; i < n; i++) {
        M[i * n + i] = mass[i];
        K[i * n + i] += k[i];
        if (i + 1 < n) {
            K[(i + 1) * n + i + 1] += k[i];
            K[(i + 1) * n + i] -= k[i]; /* (i, i+1), upper */
        }
    }
}

static const char *sign_char(double v, double vmax) { return fabs(v) < 0.1 * vmax ? "0" : v > 0 ? "+" : "-"; }

/* Label of vehicle mode x (10 DOFs, car layout) from its kinetic-energy shares. */
static void car_label(const double *x, const double *mdiag, char *label, size_t n)
{
    double e[VEH_MAX];
    for (int i = 0; i < VEH_MAX; i++) e[i] = mdiag[i] * x[i] * x[i];
    double grp[5] = {e[8], e[9], e[4] + e[6], e[5] + e[7], e[0] + e[1] + e[2] + e[3]};
    int g = 0;
    for (int k = 1; k < 5; k++)
        if (grp[k] > grp[g]) g = k;
    double tot = 0;
    for (int i = 0; i < VEH_MAX; i++) tot += e[i];
    int pct = tot > 0 ? (int)lround(100.0 * grp[g] / tot) : 0;
    if (g == 0) snprintf(label, n, "body bounce (%d %% KE)", pct);
    else if (g == 1) snprintf(label, n, "body pitch (%d %% KE)", pct);
    else if (g == 2 || g == 3) {
        int a = g == 2 ? 4 : 5, b = a + 2;
        double vmax = fmax(fabs(x[a]), fabs(x[b]));
        const char *ph = fabs(x[a]) < 0.1 * vmax ? "rear" : fabs(x[b]) < 0.1 * vmax ? "front"
                         : x[a] * x[b] > 0                              ? "in phase"
                                                                        : "anti-phase";
        snprintf(label, n, "bogie %s, %s (%d %% KE)", g == 2 ? "bounce" : "pitch", ph, pct);
    } else {
        double vmax = 0;
        for (int i = 0; i < 4; i++) vmax = fmax(vmax, fabs(x[i]));
        snprintf(label, n, "wheelsets on contact %s%s%s%s (%d %% KE)", sign_char(x[0], vmax), sign_char(x[1], vmax),
                 sign_char(x[2], vmax), sign_char(x[3], vmax), pct);
    }
}

static eeh_status vehicle_modes(const eeh_params *p, eeh_modes_report *r, eeh_error *err)
{
    if (p->vehicle_kind == EEH_VEH_LOADS) return EEH_OK;
    eeh_params q = *p;
    q.irr_kind = EEH_IRR_NONE; /* the frequencies do not depend on it; no CSV read */
    eeh_attach_set_kind(&q, NULL);
    q.cars = 1; /* the cars of a train are identical and uncoupled: each frequency is the car's, cars-fold */
    if (!(q.speed > 0) && !(q.duration > 0)) q.duration = 1.0; /* a standing vehicle still has a model */
    eeh_model *m = NULL;
    eeh_status st = eeh_model_create(&q, &m, err);
    if (st != EEH_OK) return st;
    int nv = p->vehicle_kind == EEH_VEH_CAR ? 10 : 1;
    size_t v0 = m->n - (size_t)nv;
    double K[VEH_MAX * VEH_MAX], M[VEH_MAX * VEH_MAX], f[VEH_MAX], x[VEH_MAX * VEH_MAX], mdiag[VEH_MAX];
    for (int j = 0; j < nv; j++)
        for (int i = 0; i < nv; i++) {
            double *k = eeh_sky_at(&m->prof, m->K, v0 + (size_t)i, v0 + (size_t)j);
            double *mm = eeh_sky_at(&m->prof, m->M, v0 + (size_t)i, v0 + (size_t)j);
            K[j * nv + i] = k ? *k : 0.0;
            M[j * nv + i] = mm ? *mm : 0.0;
        }
    /* wheels on their contact springs to rigid ground */
    for (int w = 0; w < m->n_wheels; w++) {
        int i = (int)(m->wheel[w].dof - v0);
        K[i * nv + i] += m->kh;
    }
    r->contact_k = m->kh;
    eeh_model_destroy(m);
    for (int i = 0; i < nv; i++) mdiag[i] = M[i * nv + i];
    if ((st = eig(nv, K, M, f, x, err)) != EEH_OK) return st;
    char note[160];
    snprintf(note, sizeof note, "eigenvalue of the model's %d-DOF vehicle block, wheels on k_h = %.4g N/m to rigid ground",
             nv, r->contact_k);
    for (int j = 0; j < nv; j++) {
        char label[64];
        if (nv == 1) snprintf(label, sizeof label, "wheelset on contact");
        else car_label(x + j * nv, mdiag, label, sizeof label);
        add(r, EEH_MODE_VEHICLE, f[j], label, note);
    }
    return EEH_OK;
}

/* Static deflection at the observation point under a load there (no
 * vehicle, no EEH, no irregularity): point stiffness = load / deflection. */
static eeh_status point_stiffness(const eeh_params *p, double *kp, eeh_error *err)
{
    eeh_params q = *p;
    q.vehicle_kind = EEH_VEH_LOADS;
    q.n_loads = 1;
    q.wheel_load = 1e5; /* N; the track is linear, any load gives the same stiffness */
    q.speed = 0.0;
    q.duration = 1.0;
    q.irr_kind = EEH_IRR_NONE;
    eeh_attach_set_kind(&q, NULL);
    eeh_model *m = NULL;
    eeh_status st = eeh_model_create(&q, &m, err);
    if (st != EEH_OK) return st;
    double *u = malloc(m->n * sizeof *u), *P = malloc((size_t)m->n_wheels * sizeof *P);
    if (!u || !P) {
        free(u);
        free(P);
        eeh_model_destroy(m);
        return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    }
    st = eeh_model_static(m, u, P, err);
    if (st == EEH_OK) *kp = q.wheel_load / eeh_model_obs(m, u);
    free(u);
    free(P);
    eeh_model_destroy(m);
    return st;
}

static eeh_status track_modes(const eeh_params *p, eeh_modes_report *r, eeh_error *err)
{
    /* the support chain of one rail seat */
    eeh_support sup;
    eeh_support_get(p, &sup);
    double mass[EEH_SUPPORT_LAYERS], k[EEH_SUPPORT_LAYERS];
    int n = eeh_support_chain(&sup, p->rail_mass * p->spacing, mass, k);
    double K[9], M[9], f[3], x[9];
    chain(n, mass, k, K, M);
    eeh_status st = eig(n, K, M, f, x, err);
    if (st != EEH_OK) return st;
    static const char *const what[3] = {"rail on pad", "slab on layer 2", "mass2 on layer 3"};
    char note[160];
    snprintf(note, sizeof note, "%d-DOF chain per rail seat: rail %.4g kg (mass x spacing) on pad%s%s (slab = mass1)", n, mass[0],
             n >= 2 ? ", mass1 on k2" : "", n >= 3 ? ", mass2 on k3" : "");
    for (int j = 0; j < n; j++) {
        const double *xj = x + j * n;
        int dom = 0;
        for (int i = 1; i < n; i++)
            if (mass[i] * xj[i] * xj[i] > mass[dom] * xj[dom] * xj[dom]) dom = i;
        char label[64];
        if (n == 1) snprintf(label, sizeof label, "%s", what[0]);
        else snprintf(label, sizeof label, "%s, rail/slab %s", what[dom], xj[0] * xj[1] > 0 ? "in phase" : "anti-phase");
        add(r, EEH_MODE_TRACK, f[j], label, note);
    }

    double s = p->spacing;
    double fpp = (PI / s) * (PI / s) * sqrt(p->rail_EI / p->rail_mass) / (2 * PI);
    add(r, EEH_MODE_TRACK, fpp, "pinned-pinned", "(pi/s)^2 sqrt(EI/m) / (2 pi): rail bay pinned at two supports");

    /* P2-type: the wheelset share of one rail on the track point stiffness */
    double kp = NAN;
    if ((st = point_stiffness(p, &kp, err)) != EEH_OK) {
        eeh_error_prefix(err, "modes: track point stiffness: ");
        return st;
    }
    r->point_stiffness = kp;
    double ks = eeh_support_flexibility(&sup);
    double kf = 1.0 / ks / s, beta = pow(kf / (4.0 * p->rail_EI), 0.25);
    r->point_stiffness_zimmermann = 2.0 * kf / beta;
    double kh = r->contact_k > 0 ? r->contact_k : INFINITY;
    double keff = 1.0 / (1.0 / kp + 1.0 / kh), mw = 0.5 * p->wheelset_mass;
    snprintf(note, sizeof note, "0.5 M_w = %.4g kg on the static point stiffness %.4g N/m (at the point) in series with k_h",
             mw, kp);
    add(r, EEH_MODE_TRACK, sqrt(keff / mw) / (2 * PI), "P2: wheelset on track", note);
    return EEH_OK;
}

static void excitation(const eeh_params *p, eeh_modes_report *r)
{
    double v = p->speed > 0 ? p->speed : NAN; /* speed 0: nothing passes */
    double lt2 = 2 * p->half_axle_spacing, lc2 = 2 * p->half_bogie_spacing;
    add(r, EEH_MODE_EXCITATION, v / lt2, "axle passing", "v / (2 l_t)");
    add(r, EEH_MODE_EXCITATION, v / lc2, "bogie passing", "v / (2 l_c)");
    add(r, EEH_MODE_EXCITATION, v / (lc2 + lt2), "car passing",
        "v / (2 l_c + 2 l_t): first to last axle of one car (overhangs are not parameters)");
    if (p->cars > 1 && p->vehicle_kind != EEH_VEH_WHEELSET)
        add(r, EEH_MODE_EXCITATION, v / p->car_length, "car repeat (train)",
            "v / vehicle.car_length: the same axle of consecutive cars");
    add(r, EEH_MODE_EXCITATION, v / p->spacing, "support passing", "v / s");
    if (eeh_irreg_kind_is_random(p->irr_kind)) {
        add(r, EEH_MODE_EXCITATION, v / p->irr_lambda_max, "irregularity band low", "v / irregularity.lambda_max");
        add(r, EEH_MODE_EXCITATION, v / p->irr_lambda_min, "irregularity band high", "v / irregularity.lambda_min");
    } else if (p->irr_kind == EEH_IRR_HARMONIC) {
        add(r, EEH_MODE_EXCITATION, v / p->irr_wavelength, "harmonic irregularity", "v / irregularity.wavelength");
    } else if (p->irr_kind == EEH_IRR_DIP || p->irr_kind == EEH_IRR_BUMP) {
        add(r, EEH_MODE_EXCITATION, v / p->irr_wavelength, p->irr_kind == EEH_IRR_DIP ? "dip passing" : "bump passing",
            "v / irregularity.wavelength (its length)");
    }
}

eeh_status eeh_modes(const eeh_params *p, eeh_modes_report *r, eeh_error *err)
{
    memset(r, 0, sizeof *r);
    r->speed = p->speed;
    r->contact_k = r->point_stiffness = r->point_stiffness_zimmermann = NAN;
    r->lever.f1 = r->lever.modal_mass = r->lever.fn = r->lever.zeta = NAN;
    r->lever_band_lo = r->lever_band_hi = NAN;
    eeh_status st = eeh_params_check(p, err);
    if (st != EEH_OK) return st;
    if (p->run_kind != EEH_RUN_TRACK)
        return eeh_fail(err, EEH_E_INPUT, "key 'run.kind': modes need the track kind (allowed: track)");
    if ((st = vehicle_modes(p, r, err)) != EEH_OK) return st;
    if ((st = track_modes(p, r, err)) != EEH_OK) return st;
    excitation(p, r);
    const eeh_attach_modes *km = eeh_attach_kind(p) ? eeh_attach_kind(p)->modes : NULL;
    if (km) { /* the EEH's own modes (the lever's) */
        double f[3];
        if ((st = km->freqs(p, f, 3, err)) != EEH_OK) return st;
        for (int i = 0; i < 3; i++) {
            char label[64];
            snprintf(label, sizeof label, "%s %d", km->label, i + 1);
            add(r, EEH_MODE_LEVER, f[i], label, km->note);
        }
        if ((st = km->mode1(p, &r->lever, err)) != EEH_OK) return st;
        eeh_lever_band(&r->lever, &r->lever_band_lo, &r->lever_band_hi);
    }
    return EEH_OK;
}

/* record.c: the recorded channels and the window metrics. Every rms, mean
 * and max of a run is taken over the window [t_win0, t_win1] only. */
#include "observe/record.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "model/spectrum.h"
#include "model/vehicle.h"
#include "observe/harvest.h"

/* channel names of wheels 1..EEH_MAX_WHEELS (64), front first: F_w1 ... F_w64 */
#define D10(p, t) p t "0", p t "1", p t "2", p t "3", p t "4", p t "5", p t "6", p t "7", p t "8", p t "9"
#define WHEEL_NAMES(p)                                                                                           \
    p "1", p "2", p "3", p "4", p "5", p "6", p "7", p "8", p "9", D10(p, "1"), D10(p, "2"), D10(p, "3"),         \
        D10(p, "4"), D10(p, "5"), p "60", p "61", p "62", p "63", p "64"
static const char *const wname_F[] = {WHEEL_NAMES("F_w")};
static const char *const wname_r[] = {WHEEL_NAMES("r_w")};
_Static_assert(sizeof wname_F / sizeof wname_F[0] == EEH_MAX_WHEELS, "a channel name per wheel");

static int add(eeh_trace *tr, const char *name, const char *unit)
{
    if (tr->n_channels >= EEH_TRACE_CHANNELS) return -1; /* not reached: sized for the largest train and array */
    int c = (int)tr->n_channels++;
    tr->names[c] = name;
    tr->units[c] = unit;
    return c;
}

/* every other name and unit eeh_recorder_init gives a channel */
static const char *const fixed_names[] = {"t",     "x_front", "z_rail", "v_rail", "a_rail",      "a_body",     "F_pad",
                                          "z_slab", "v_slab", "a_slab", "z_tip",  "v_tip", "F_harvester", "P_electric",
                                          "I_coil", "U_oc",   "U_load", "M_lever", "M_hinge", "V_store"};
static const char *const fixed_units[] = {"s", "m", "m/s", "m/s^2", "N", "W", "A", "V", "N m"};

static const char *find_in(const char *const *t, size_t n, const char *x)
{
    for (size_t i = 0; i < n; i++)
        if (!strcmp(t[i], x)) return t[i];
    return NULL;
}

int eeh_recorder_static_names(eeh_trace *tr)
{
    for (size_t c = 0; c < tr->n_channels; c++) {
        const char *n = tr->names[c], *u = tr->units[c];
        const char *sn = find_in(fixed_names, sizeof fixed_names / sizeof *fixed_names, n);
        if (!sn) sn = find_in(wname_F, EEH_MAX_WHEELS, n);
        if (!sn) sn = find_in(wname_r, EEH_MAX_WHEELS, n);
        for (int j = 0; !sn && j < EEH_CH_COUNT; j++) sn = find_in(eeh_ch_name[j], EEH_MAX_EEH, n);
        const char *su = find_in(fixed_units, sizeof fixed_units / sizeof *fixed_units, u);
        if (!sn || !su) return -1;
        tr->names[c] = sn, tr->units[c] = su;
    }
    return 0;
}

/* the harvester of the array at place k (attachment k), NULL without */
static const eeh_attachment *array_harvester(const eeh_model *m, int k)
{
    return (size_t)k < m->n_att && m->att[k].ops->sample ? &m->att[k] : NULL;
}

int eeh_recorder_init(eeh_recorder *rec, const eeh_model *m, eeh_trace *tr)
{
    memset(rec, 0, sizeof *rec);
    rec->m = m;
    rec->tr = tr;
    eeh_trace_destroy(tr);
    rec->c_t = add(tr, "t", "s");
    rec->c_x = add(tr, "x_front", "m");
    rec->c_z = add(tr, "z_rail", "m");
    rec->c_v = add(tr, "v_rail", "m/s");
    rec->c_a = add(tr, "a_rail", "m/s^2");
    rec->c_F = (int)tr->n_channels;
    for (int i = 0; i < m->n_wheels; i++) add(tr, wname_F[i], "N");
    rec->c_r = (int)tr->n_channels;
    for (int i = 0; i < m->n_wheels; i++) add(tr, wname_r[i], "m");
    rec->c_body = m->body_dof != EEH_NONE ? add(tr, "a_body", "m/s^2") : -1;
    rec->c_pad = add(tr, "F_pad", "N");
    rec->c_ztip = rec->c_vtip = rec->c_Fh = rec->c_P = -1;
    rec->c_zs = rec->c_vs = rec->c_as = rec->c_I = rec->c_Uoc = rec->c_Ul = rec->c_M = rec->c_Mh = rec->c_Vst = -1;
    rec->base_dof = eeh_model_obs_base(m);
    rec->eeh = eeh_model_harvester(m);
    if (rec->base_dof != EEH_NONE) { /* the one-way lever run is driven by these */
        rec->c_zs = add(tr, "z_slab", "m");
        rec->c_vs = add(tr, "v_slab", "m/s");
        rec->c_as = add(tr, "a_slab", "m/s^2");
    }
    if (rec->eeh) {
        rec->c_ztip = add(tr, "z_tip", "m");
        rec->c_vtip = add(tr, "v_tip", "m/s");
        rec->c_Fh = add(tr, "F_harvester", "N");
        rec->c_P = add(tr, "P_electric", "W");
        rec->c_I = add(tr, "I_coil", "A");
        rec->c_Uoc = add(tr, "U_oc", "V");
        rec->c_Ul = add(tr, "U_load", "V");
        if (eeh_lever_has_stress(&m->p)) rec->c_M = add(tr, "M_lever", "N m");
        eeh_sn_curve sn;
        if (eeh_harv_sn(&m->p, &sn)) rec->c_Mh = add(tr, "M_hinge", "N m");
        if (eeh_lever_has_bridge(&m->p)) rec->c_Vst = add(tr, "V_store", "V");
    }
    /* the array: harvester 1's channels are the ones above; harvesters
     * k = 2.. get rail, slab (the one-way drive) and harvester channels
     * named NAME_k */
    int *c0 = rec->c_e[0];
    const int first[EEH_CH_COUNT] = {rec->c_z, rec->c_v,  rec->c_a,  rec->c_zs, rec->c_vs, rec->c_as, rec->c_ztip,
                                     rec->c_vtip, rec->c_Fh, rec->c_P, rec->c_I, rec->c_Uoc, rec->c_Ul, rec->c_M, rec->c_Mh, rec->c_Vst};
    memcpy(c0, first, sizeof first);
    for (int k = 1; k < m->n_place; k++) {
        int harv = array_harvester(m, k) != NULL, *c = rec->c_e[k];
        for (int j = 0; j < EEH_CH_COUNT; j++) {
            int on = j <= EEH_CH_A_RAIL   ? 1
                   : j <= EEH_CH_A_SLAB   ? m->place[k].base_dof != EEH_NONE
                   : j < EEH_CH_M_LEVER   ? harv
                   : j == EEH_CH_M_LEVER  ? harv && rec->c_M >= 0
                   : j == EEH_CH_M_HINGE  ? harv && rec->c_Mh >= 0
                                          : harv && rec->c_Vst >= 0;
            c[j] = on ? add(tr, eeh_ch_name[j][k], eeh_ch_unit[j]) : -1;
        }
    }
    return 0;
}

int eeh_recorder_sample(void *ctx, double t, const double *q, const double *v, const double *a, const double *P,
                        const eeh_cgeom *g)
{
    eeh_recorder *rec = ctx;
    const eeh_model *m = rec->m;
    eeh_trace *tr = rec->tr;
    if (rec->progress && ++rec->n_sampled % EEH_PROGRESS_STEPS == 0)
        rec->progress(rec->progress_ctx, rec->progress_run, t, m->t_end);
    double *row = eeh_trace_append(tr);
    if (!row) {
        rec->failed = 1;
        return 1;
    }
    size_t od = m->node_dof[m->obs_node];
    row[rec->c_t] = t;
    row[rec->c_x] = m->x_front0 + m->speed * t - m->obs_x;
    row[rec->c_z] = q[od];
    row[rec->c_v] = v[od];
    row[rec->c_a] = a[od];
    for (int i = 0; i < m->n_wheels; i++) {
        row[rec->c_F + i] = P[i];
        row[rec->c_r + i] = g[i].r;
    }
    if (rec->c_body >= 0) row[rec->c_body] = a[m->body_dof];
    row[rec->c_pad] = eeh_support_pad_force(&m->support, &m->seat[m->obs_seat], q, v);
    if (rec->c_zs >= 0) {
        row[rec->c_zs] = q[rec->base_dof];
        row[rec->c_vs] = v[rec->base_dof];
        row[rec->c_as] = a[rec->base_dof];
    }
    if (rec->c_ztip >= 0) {
        eeh_harv_sample hs;
        eeh_harvester_sample(m, rec->eeh, q, v, &hs);
        row[rec->c_ztip] = hs.z_rel;
        row[rec->c_vtip] = hs.v_rel;
        row[rec->c_Fh] = hs.force;
        row[rec->c_P] = hs.power;
        row[rec->c_I] = hs.current;
        row[rec->c_Uoc] = hs.u_oc;
        row[rec->c_Ul] = hs.u_load;
        if (rec->c_M >= 0) row[rec->c_M] = hs.moment;
        if (rec->c_Mh >= 0) row[rec->c_Mh] = hs.moment_hinge;
        if (rec->c_Vst >= 0) row[rec->c_Vst] = rec->store_v[0];
    }
    for (int k = 1; k < m->n_place; k++) {
        const eeh_place *pl = &m->place[k];
        const int *c = rec->c_e[k];
        row[c[EEH_CH_Z_RAIL]] = q[pl->rail_dof];
        row[c[EEH_CH_V_RAIL]] = v[pl->rail_dof];
        row[c[EEH_CH_A_RAIL]] = a[pl->rail_dof];
        if (c[EEH_CH_Z_SLAB] >= 0) {
            row[c[EEH_CH_Z_SLAB]] = q[pl->base_dof];
            row[c[EEH_CH_V_SLAB]] = v[pl->base_dof];
            row[c[EEH_CH_A_SLAB]] = a[pl->base_dof];
        }
        if (c[EEH_CH_Z_TIP] >= 0) {
            eeh_harv_sample hs;
            eeh_harvester_sample(m, array_harvester(m, k), q, v, &hs);
            row[c[EEH_CH_Z_TIP]] = hs.z_rel;
            row[c[EEH_CH_V_TIP]] = hs.v_rel;
            row[c[EEH_CH_F_HARVESTER]] = hs.force;
            row[c[EEH_CH_P_ELECTRIC]] = hs.power;
            row[c[EEH_CH_I_COIL]] = hs.current;
            row[c[EEH_CH_U_OC]] = hs.u_oc;
            row[c[EEH_CH_U_LOAD]] = hs.u_load;
            if (c[EEH_CH_M_LEVER] >= 0) row[c[EEH_CH_M_LEVER]] = hs.moment;
            if (c[EEH_CH_M_HINGE] >= 0) row[c[EEH_CH_M_HINGE]] = hs.moment_hinge;
            if (c[EEH_CH_V_STORE] >= 0) row[c[EEH_CH_V_STORE]] = rec->store_v[k];
        }
    }
    return 0;
}

/* Every wheel as it passes the harvester(s): wheel w at sample row i is
 * within observe.window_margin of harvester k (track position from the
 * recorded front-wheel position and the wheel's offset). Fills the
 * force_*_at_eeh figures, per car and per harvester place; NAN where no
 * wheel came that near. */
static void forces_at_eeh(const eeh_recorder *rec, eeh_summary *s)
{
    const eeh_model *m = rec->m;
    const eeh_trace *tr = rec->tr;
    double xk[EEH_MAX_EEH];
    int nk = eeh_params_eeh_offsets(&m->p, xk);
    int cars = m->p.cars > 1 ? m->p.cars : 1, per = m->n_wheels / cars;
    if (per < 1 || cars > EEH_MAX_CARS) return;
    double h = m->p.window_margin + 1e-9, fmax = -INFINITY, fmin = INFINITY;
    double cmax[EEH_MAX_CARS], cmin[EEH_MAX_CARS], kmax[EEH_MAX_EEH];
    for (int c = 0; c < cars; c++) cmax[c] = -INFINITY, cmin[c] = INFINITY;
    for (int k = 0; k < nk; k++) kmax[k] = -INFINITY;
    for (size_t i = 0; i < tr->n_samples; i++) {
        double t = eeh_trace_at(tr, i, rec->c_t);
        if (t < m->t_win0 - 1e-12 || t > m->t_win1 + 1e-12) continue;
        double xf = eeh_trace_at(tr, i, rec->c_x); /* front wheel, from the observation point */
        for (int w = 0; w < m->n_wheels; w++) {
            double x = xf - m->wheel[w].offset, f = eeh_trace_at(tr, i, rec->c_F + w);
            int near = 0;
            for (int k = 0; k < nk; k++)
                if (fabs(x - xk[k]) <= h) {
                    near = 1;
                    if (f > kmax[k]) kmax[k] = f;
                }
            if (!near) continue;
            int c = w / per;
            if (f > cmax[c]) cmax[c] = f;
            if (f < cmin[c]) cmin[c] = f;
            if (f > fmax) fmax = f;
            if (f < fmin) fmin = f;
        }
    }
#define FIN(v) (isfinite(v) ? (v) : NAN)
    s->force_max_at_eeh = FIN(fmax);
    s->force_min_at_eeh = FIN(fmin);
    s->n_cars = cars;
    for (int c = 0; c < cars; c++) {
        s->car_force_max_at_eeh[c] = FIN(cmax[c]);
        s->car_force_min_at_eeh[c] = FIN(cmin[c]);
    }
    for (int k = 0; k < nk; k++) s->eeh_force_max_at[k] = FIN(kmax[k]);
#undef FIN
}

/* ref_vel_cdf of a PAF reference run (eeh_summary): the rail harvester's
 * velocity (harvester 0, at the observation point) or, without an EEH, the
 * rail's relative to the slab there. Left NAN when out of memory (then
 * band_share is NAN: a figure missing, not a failed run). */
static void ref_spectrum(const eeh_recorder *rec, eeh_summary *s)
{
    const eeh_model *m = rec->m;
    const eeh_trace *tr = rec->tr;
    int c = -1, cs = -1;
    const eeh_attach_ops *kind = eeh_attach_kind(&m->p);
    if (kind && !kind->reference && rec->c_vtip >= 0) c = rec->c_e[0][EEH_CH_V_TIP]; /* its own reference */
    else if (!kind) c = rec->c_v, cs = rec->c_vs;
    if (c < 0 || tr->n_samples < 2) return;
    double *x = malloc(tr->n_samples * sizeof *x);
    if (!x) return;
    size_t n = 0;
    double t0 = NAN, t1 = NAN;
    for (size_t i = 0; i < tr->n_samples; i++) {
        double t = eeh_trace_at(tr, i, rec->c_t);
        if (t < m->t_win0 - 1e-12 || t > m->t_win1 + 1e-12) continue;
        if (n == 0) t0 = t;
        t1 = t;
        x[n++] = eeh_trace_at(tr, i, c) - (cs >= 0 ? eeh_trace_at(tr, i, cs) : 0.0);
    }
    eeh_error err = {0};
    if (n >= 2) eeh_spectrum_cdf(x, n, (t1 - t0) / (double)(n - 1), s->ref_vel_cdf, &err);
    free(x);
}

void eeh_recorder_metrics(const eeh_recorder *rec, eeh_summary *s)
{
    const eeh_model *m = rec->m;
    const eeh_trace *tr = rec->tr;
    double fmax = -INFINITY, fmin = INFINITY, zmax = -INFINITY, v2 = 0, a2 = 0, amax = 0, b2 = 0, padmax = 0;
    size_t cnt = 0, lost = 0;
    eeh_harv_acc ha[EEH_MAX_EEH];
    for (int k = 0; k < m->n_place || k == 0; k++) {
        eeh_harv_acc_init(&ha[k], m->t_win0, m->t_win1);
        if (rec->c_vtip >= 0) eeh_harv_acc_device(&ha[k], &m->p);
    }
    for (size_t i = 0; i < tr->n_samples; i++) {
        double t = eeh_trace_at(tr, i, rec->c_t);
        if (t < m->t_win0 - 1e-12 || t > m->t_win1 + 1e-12) continue;
        cnt++;
        int off = 0;
        for (int w = 0; w < m->n_wheels; w++) {
            double f = eeh_trace_at(tr, i, rec->c_F + w);
            if (f > fmax) fmax = f;
            if (f < fmin) fmin = f;
            if (m->wheel[w].dof != EEH_NONE && f <= 0) off = 1;
        }
        lost += (size_t)off;
        double z = eeh_trace_at(tr, i, rec->c_z), v = eeh_trace_at(tr, i, rec->c_v), a = eeh_trace_at(tr, i, rec->c_a);
        if (z > zmax) zmax = z;
        v2 += v * v;
        a2 += a * a;
        if (fabs(a) > amax) amax = fabs(a);
        if (rec->c_body >= 0) {
            double b = eeh_trace_at(tr, i, rec->c_body);
            b2 += b * b;
        }
        double fp = fabs(eeh_trace_at(tr, i, rec->c_pad));
        if (fp > padmax) padmax = fp;
        for (int k = 0; rec->c_vtip >= 0 && k < m->n_place; k++) {
            const int *c = rec->c_e[k];
            eeh_harv_sample hs = {eeh_trace_at(tr, i, c[EEH_CH_Z_TIP]),       eeh_trace_at(tr, i, c[EEH_CH_V_TIP]),
                                  eeh_trace_at(tr, i, c[EEH_CH_I_COIL]),      eeh_trace_at(tr, i, c[EEH_CH_F_HARVESTER]),
                                  eeh_trace_at(tr, i, c[EEH_CH_P_ELECTRIC]),  eeh_trace_at(tr, i, c[EEH_CH_U_OC]),
                                  eeh_trace_at(tr, i, c[EEH_CH_U_LOAD]),
                                  c[EEH_CH_M_LEVER] >= 0 ? eeh_trace_at(tr, i, c[EEH_CH_M_LEVER]) : NAN,
                                  c[EEH_CH_M_HINGE] >= 0 ? eeh_trace_at(tr, i, c[EEH_CH_M_HINGE]) : NAN,
                                  c[EEH_CH_V_STORE] >= 0 ? eeh_trace_at(tr, i, c[EEH_CH_V_STORE]) : NAN};
            eeh_harv_acc_add(&ha[k], t, &hs);
        }
    }
    double nn = cnt ? (double)cnt : NAN;
    s->static_wheel_load = m->P0;
    s->force_max = fmax;
    s->force_min = fmin;
    s->rail_disp_max = zmax;
    s->rail_vel_rms = sqrt(v2 / nn);
    s->rail_acc_rms = sqrt(a2 / nn);
    s->rail_acc_max = amax;
    s->body_acc_rms = rec->c_body >= 0 ? sqrt(b2 / nn) : NAN;
    s->support_force_max = padmax;
    s->contact_lost = lost > 0;
    s->loss_samples = (double)lost;
    s->window_start = m->t_win0;
    s->window_end = m->t_win1;
    size_t nc = eeh_irreg_count(m->irr);
    s->irregularity_components = nc ? (double)nc : NAN;
    forces_at_eeh(rec, s);
    if (rec->c_vtip >= 0) {
        eeh_summary per[EEH_MAX_EEH];
        double x[EEH_MAX_EEH];
        eeh_params_eeh_offsets(&m->p, x); /* the offsets as given (place[k].x has obs_x added) */
        for (int k = 0; k < m->n_place; k++) eeh_harv_acc_finish(&ha[k], &m->p, &per[k]);
        eeh_harv_array(per, m->n_place, x, 0, s);
    }
    ref_spectrum(rec, s);
}

void eeh_trace_destroy(eeh_trace *tr)
{
    if (!tr) return;
    free(tr->data);
    memset(tr, 0, sizeof *tr);
}

double *eeh_trace_append(eeh_trace *tr)
{
    if (tr->n_samples == tr->cap) {
        size_t cap = tr->cap ? 2 * tr->cap : 4096;
        double *d = realloc(tr->data, cap * tr->n_channels * sizeof *d);
        if (!d) return NULL;
        tr->data = d;
        tr->cap = cap;
    }
    return tr->data + tr->n_samples++ * tr->n_channels;
}

int eeh_trace_channel(const eeh_trace *tr, const char *name)
{
    for (size_t c = 0; c < tr->n_channels; c++)
        if (strcmp(tr->names[c], name) == 0) return (int)c;
    return -1;
}

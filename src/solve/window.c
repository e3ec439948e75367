/* window.c: see window.h. */
#include "solve/window.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "eeh/sim.h"
#include "model/support.h"

#define PI 3.14159265358979323846
#define BAND_POINTS 1000 /* frequencies sampled in (0, f_max] */

/* The slowest free wave at w: decay rate (1/m, Im kappa) and wavenumber
 * (1/m, |Re kappa|) of the root of EI kappa^4 = m w^2 - K(w)/s with the
 * smallest |imaginary part| (0 for an undamped propagating wave). */
static void free_wave(const eeh_params *p, const eeh_support *sup, double w, double *decay, double *wavenumber)
{
    double complex z = (p->rail_mass * w * w - eeh_support_dynamic_stiffness(sup, w) / p->spacing) / p->rail_EI;
    double complex k = cpow(z, 0.25);
    *decay = INFINITY;
    *wavenumber = 0;
    for (int j = 0; j < 4; j++, k *= I) /* the roots come in pairs +-kappa */
        if (fabs(cimag(k)) < *decay) {
            *decay = fabs(cimag(k));
            *wavenumber = fabs(creal(k));
        }
}

void eeh_window_lengths(const eeh_params *p, double v, double *wake, double *front)
{
    eeh_support sup;
    eeh_support_get(p, &sup);
    double fpp = (PI / p->spacing) * (PI / p->spacing) * sqrt(p->rail_EI / p->rail_mass) / (2 * PI);
    double fmax = fmin(1.0 / (EEH_STEPS_PER_PERIOD * p->dt), fpp), mw = INFINITY, mf = INFINITY;
    for (int i = 1; i <= BAND_POINTS; i++) {
        double w = 2 * PI * fmax * i / BAND_POINTS, w2 = w * (1 + 1e-6), d, r, d2, r2;
        free_wave(p, &sup, w, &d, &r);
        free_wave(p, &sup, w2, &d2, &r2);
        /* group velocity; an evanescent wave (Re kappa not increasing): none */
        double cg = r2 > r ? (w2 - w) / (r2 - r) : INFINITY;
        double muw = isinf(cg) ? d : d * cg / (v + cg), muf = cg > v && !isinf(cg) ? d * cg / (cg - v) : d;
        if (muw < mw) mw = muw;
        if (muf < mf) mf = muf;
    }
    double lt = log(1.0 / EEH_WINDOW_TAIL);
    *wake = mw > 0 ? lt / mw : INFINITY;
    *front = mf > 0 ? lt / mf : INFINITY;
}

/* wake and front with the end_margin minimum */
static void lengths(const eeh_model *m, double *wake, double *front)
{
    eeh_window_lengths(&m->p, m->speed, wake, front);
    *wake = fmax(*wake, m->p.end_margin);
    *front = fmax(*front, m->p.end_margin);
}

int eeh_window_applies(const eeh_model *m)
{
    if (m->p.rail == EEH_RAIL_FULL || !(m->speed > 0) || m->force || m->n_wheels <= 0 || m->n_nodes <= 1) return 0;
    if (m->p.rail == EEH_RAIL_SLIDING) return 1;
    double wake, front;
    lengths(m, &wake, &front);
    double s = m->p.spacing, span = m->wheel[m->n_wheels - 1].offset + wake + front;
    double train = ceil(span / s) * s + EEH_WINDOW_STRIDE * s; /* as eeh_window_update snaps it */
    return train <= EEH_WINDOW_AUTO * (m->node_x[m->n_nodes - 1] - m->node_x[0]);
}

int eeh_window_init(eeh_window *w, const eeh_model *m)
{
    memset(w, 0, sizeof *w);
    w->m = m;
    w->vstart = m->vstart; /* the model's own record (was re-derived from the wheel and body DOFs) */
    w->x_lo = w->x_hi = NAN;
    lengths(m, &w->wake, &w->front);
    w->obs = -1;
    w->dof = malloc((m->n ? m->n : 1) * sizeof *w->dof);
    w->map = malloc((m->n ? m->n : 1) * sizeof *w->map);
    w->first = malloc((m->n ? m->n : 1) * sizeof *w->first);
    w->f0 = malloc((m->n ? m->n : 1) * sizeof *w->f0);
    if (!w->dof || !w->map || !w->first || !w->f0) {
        eeh_window_free(w);
        return -1;
    }
    for (size_t i = 0; i < m->n; i++) w->map[i] = -1;
    return 0;
}

static void free_system(eeh_window *w)
{
    eeh_profile_free(&w->prof);
    free(w->M);
    free(w->C);
    free(w->K);
    free(w->f0);
    w->M = w->C = w->K = w->f0 = NULL;
    w->cap = 0;
}

void eeh_window_free(eeh_window *w)
{
    free_system(w);
    free(w->dof);
    free(w->map);
    free(w->first);
    memset(w, 0, sizeof *w);
}

/* First node at x >= lo and last node at x <= hi (node_x increasing). */
static void node_range(const eeh_model *m, double lo, double hi, size_t *a, size_t *b)
{
    size_t i = 0, n = m->n_nodes;
    while (i < n && m->node_x[i] < lo - 1e-9) i++;
    size_t j = i;
    while (j + 1 < n && m->node_x[j + 1] <= hi + 1e-9) j++;
    *a = i < n ? i : n - 1;
    *b = j;
}

/* DOFs of nodes a..b with what is numbered after them (supports, the EEH):
 * [node_dof[a], node_dof[b + 1]), the last node up to the vehicle. */
static void dof_range(const eeh_window *w, size_t a, size_t b, size_t r[2])
{
    const eeh_model *m = w->m;
    r[0] = m->node_dof[a];
    r[1] = b + 1 < m->n_nodes ? m->node_dof[b + 1] : w->vstart;
}

int eeh_window_update(eeh_window *w, double t, int *changed)
{
    const eeh_model *m = w->m;
    const eeh_params *p = &m->p;
    *changed = 0;
    double s = p->spacing, em = p->end_margin;
    double xf = m->x_front0 + m->speed * t, xr = xf - m->wheel[m->n_wheels - 1].offset;
    /* the train range: its front snapped outwards to a multiple of
     * EEH_WINDOW_STRIDE bays, its length fixed (so both ends move at once,
     * every EEH_WINDOW_STRIDE bays) and enough for the wake behind the
     * last wheel whatever the front's snapping */
    double js = s * EEH_WINDOW_STRIDE, span = xf - xr + w->wake + w->front;
    double hi = ceil((xf + w->front) / js) * js, lo = hi - (ceil(span / s) * s + js);
    /* the observation range while the evaluation window is open (the
     * step times are s dt; half a step of slack for their rounding) */
    int obs = t <= m->t_win1 + 0.5 * p->dt;
    if (lo == w->x_lo && hi == w->x_hi && obs == w->obs) return 0;
    w->x_lo = lo;
    w->x_hi = hi;
    w->obs = obs;
    *changed = 1;

    /* the ranges: train, observation point (snapped alike), vehicle */
    size_t r[3][2], a, b;
    node_range(m, lo, hi, &a, &b);
    dof_range(w, a, b, r[0]);
    if (obs) {
        double x_last = m->place[m->n_place - 1].x; /* an array's last harvester (else obs_x) */
        node_range(m, floor((m->obs_x - em) / s) * s, ceil((x_last + em) / s) * s, &a, &b);
        dof_range(w, a, b, r[1]);
    } else {
        r[1][0] = r[1][1] = r[0][0]; /* empty */
    }
    r[2][0] = w->vstart;
    r[2][1] = m->n;
    for (size_t k = 0; k < w->na; k++) w->map[w->dof[k]] = -1;
    w->na = 0;
    /* union in increasing order (train and observation ranges may overlap in either order) */
    if (r[1][0] < r[0][0]) {
        size_t t0 = r[0][0], t1 = r[0][1];
        r[0][0] = r[1][0];
        r[0][1] = r[1][1];
        r[1][0] = t0;
        r[1][1] = t1;
    }
    for (int k = 0; k < 3; k++)
        for (size_t d = r[k][0]; d < r[k][1]; d++)
            if (w->map[d] < 0) {
                w->map[d] = (long)w->na;
                w->dof[w->na++] = d;
            }

    /* profile: column k's first row is the first window DOF at or after the
     * model column's first row */
    eeh_profile_free(&w->prof);
    size_t na = w->na, *first = w->first;
    for (size_t k = 0; k < na; k++) {
        size_t f = m->prof.first[w->dof[k]], lo_k = 0, hi_k = k;
        while (lo_k < hi_k) {
            size_t mid = (lo_k + hi_k) / 2;
            if (w->dof[mid] < f)
                lo_k = mid + 1;
            else
                hi_k = mid;
        }
        first[k] = lo_k;
    }
    if (eeh_profile_init(&w->prof, na, first)) return -1;
    /* the values' storage is kept from move to move (grown when needed):
     * allocating it anew each bay cost page faults: the kernel took 17 % of
     * the 8x duration run (perf), 4 % with the storage kept */
    size_t nnz = w->prof.nnz;
    if (nnz > w->cap) {
        double *b[3] = {realloc(w->M, nnz * sizeof *w->M), NULL, NULL};
        if (b[0]) w->M = b[0];
        if (b[0] && (b[1] = realloc(w->C, nnz * sizeof *w->C))) w->C = b[1];
        if (b[1] && (b[2] = realloc(w->K, nnz * sizeof *w->K))) w->K = b[2];
        if (!b[2]) return -1;
        w->cap = nnz;
    }
    for (size_t k = 0; k < na; k++) {
        size_t j = w->dof[k], fk = w->prof.first[k];
        w->f0[k] = m->f0[j];
        for (size_t i = fk; i <= k; i++) {
            size_t e = m->prof.ptr[j] + (w->dof[i] - m->prof.first[j]), o = w->prof.ptr[k] + (i - fk);
            w->M[o] = m->M[e];
            w->C[o] = m->C[e];
            w->K[o] = m->K[e];
        }
    }
    return 0;
}

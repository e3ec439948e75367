/* window.c: see window.h. */
#include "solve/window.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int eeh_window_applies(const eeh_model *m)
{
    return m->p.rail == EEH_RAIL_SLIDING && m->speed > 0 && !m->force && m->n_wheels > 0 && m->n_nodes > 1;
}

int eeh_window_init(eeh_window *w, const eeh_model *m)
{
    memset(w, 0, sizeof *w);
    w->m = m;
    w->vstart = m->vstart; /* the model's own record (was re-derived from the wheel and body DOFs) */
    w->x_lo = w->x_hi = NAN;
    w->obs = -1;
    w->dof = malloc((m->n ? m->n : 1) * sizeof *w->dof);
    w->map = malloc((m->n ? m->n : 1) * sizeof *w->map);
    if (!w->dof || !w->map) {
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
}

void eeh_window_free(eeh_window *w)
{
    free_system(w);
    free(w->dof);
    free(w->map);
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
    double lo = floor((xr - fmax(em, EEH_WINDOW_WAKE)) / s) * s, hi = ceil((xf + em) / s) * s;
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
    free_system(w);
    size_t na = w->na, *first = malloc((na ? na : 1) * sizeof *first);
    if (!first) return -1;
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
    int rc = eeh_profile_init(&w->prof, na, first);
    free(first);
    if (rc) return -1;
    size_t nnz = w->prof.nnz;
    w->M = malloc((nnz ? nnz : 1) * sizeof *w->M);
    w->C = malloc((nnz ? nnz : 1) * sizeof *w->C);
    w->K = malloc((nnz ? nnz : 1) * sizeof *w->K);
    w->f0 = malloc((na ? na : 1) * sizeof *w->f0);
    if (!w->M || !w->C || !w->K || !w->f0) return -1;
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

/* mesh.c: see mesh.h. */
#include "model/mesh.h"

#include <math.h>
#include <stdlib.h>

#include "model/model.h"

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int eeh_mesh_bay_fractions(int n, const double *phis, int nphi, double *fr)
{
    const double phi = phis[0];
    int k = 0;
    for (int j = 0; j < n; j++) fr[k++] = (double)j / n;
    double tol = 0.25 / n;
    int replaced = 0, pinned = -1; /* pinned: the regular node the observation point took */
    for (int j = 0; j < k; j++)
        if (fabs(fr[j] - phi) < tol) {
            fr[j] = phi;
            replaced = 1;
            pinned = j;
        }
    if (fabs(1.0 - phi) < tol) { /* phi close to 1: put the node at phi, not at the next support */
        fr[k++] = phi;
        replaced = 1;
    }
    if (!replaced) fr[k++] = phi;
    int regular[EEH_MESH_FR_MAX] = {0}; /* fr[j] still the regular node j/n */
    /* the observation point's node is never moved to a harvester's place
     * (it was, when phi fell on a regular node: "no rail node at the
     * observation point" for eeh.positions = 0, 0.63) */
    for (int j = 1; j < n; j++) regular[j] = fr[j] == (double)j / n && j != pinned;
    for (int e = 1; e < nphi; e++) {
        double f = phis[e];
        int have = 0, near = -1;
        for (int j = 0; j < k && !have; j++) have = fabs(fr[j] - f) < 1e-9;
        if (have) continue;
        for (int j = 1; j < n; j++)
            if (regular[j] && fabs(fr[j] - f) < tol) near = j;
        if (near >= 0) {
            fr[near] = f;
            regular[near] = 0;
        } else {
            fr[k++] = f;
        }
    }
    qsort(fr, (size_t)k, sizeof *fr, cmp_double);
    return k;
}

int eeh_mesh_eeh_fractions(const eeh_params *p, double *phis, double xo[EEH_MAX_EEH])
{
    int ne = eeh_params_eeh_offsets(p, xo), n = p->elements_per_bay;
    phis[0] = p->obs_offset / p->spacing;
    for (int e = 1; e < ne; e++) {
        double u = (p->obs_offset + xo[e]) / p->spacing, f = u - floor(u), g = nearbyint(f * n) / n;
        if (fabs(f - g) < 1e-9) f = g >= 1.0 ? 0.0 : g;
        phis[e] = f;
    }
    return ne;
}

static int is_seat(double x, double s)
{
    double xs = x / s;
    return fabs(xs - nearbyint(xs)) < 1e-9;
}

/* the node nearest to x (the first of equals) */
static size_t nearest_node(const eeh_model *m, double x)
{
    size_t best = 0;
    for (size_t i = 0; i < m->n_nodes; i++)
        if (fabs(m->node_x[i] - x) < fabs(m->node_x[best] - x)) best = i;
    return best;
}

/* the seat nearest to x (the first of equals; tol: equal within tol, so
 * that a harvester mid-bay goes to the earlier seat whatever its position
 * rounds to), EEH_NONE without seats */
static size_t nearest_seat(const eeh_model *m, double x, double tol)
{
    size_t best = EEH_NONE;
    double d = INFINITY;
    for (size_t k = 0; k < m->n_seats; k++)
        if (fabs(m->node_x[m->seat[k].node] - x) < d - tol) {
            d = fabs(m->node_x[m->seat[k].node] - x);
            best = k;
        }
    return best;
}

eeh_status eeh_mesh_build(eeh_model *m, double xmin, double xmax, double travel, eeh_error *err)
{
    const eeh_params *p = &m->p;
    double s = p->spacing;
    long kmin = (long)floor(xmin / s), kmax = (long)ceil(xmax / s);
    if (kmax - kmin < 2) kmax = kmin + 2;
    long nbays = kmax - kmin;
    if (nbays > 20000)
        return eeh_fail(err, EEH_E_INPUT, "track of %ld bays is too long (travel %g m)", nbays, travel);
    /* the array's places, then every attachment's position (the same
     * places, or more attachments of eeh_model_create_with), snapped alike */
    const int n = p->elements_per_bay;
    double xo[EEH_MAX_EEH];
    double *phis = malloc((EEH_MAX_EEH + m->n_att) * sizeof *phis);
    double *fr = malloc((EEH_MESH_FR_MAX + m->n_att) * sizeof *fr);
    if (!phis || !fr) {
        free(phis);
        free(fr);
        return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    }
    int ne = eeh_mesh_eeh_fractions(p, phis, xo), nphi = ne;
    for (size_t a = 0; a < m->n_att; a++) {
        double u = m->att[a].x / s, f = u - floor(u), g = nearbyint(f * n) / n;
        if (fabs(f - g) < 1e-9) f = g >= 1.0 ? 0.0 : g;
        phis[nphi++] = f;
    }
    int nf = eeh_mesh_bay_fractions(n, phis, nphi, fr);
    free(phis);
    m->n_nodes = (size_t)(nbays * nf + 1);
    m->node_x = malloc(m->n_nodes * sizeof *m->node_x);
    m->node_dof = malloc(m->n_nodes * sizeof *m->node_dof);
    m->seat = malloc((size_t)(nbays + 1) * sizeof *m->seat);
    if (!m->node_x || !m->node_dof || !m->seat) {
        free(fr);
        return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    }
    size_t in = 0;
    for (long b = 0; b < nbays; b++)
        for (int j = 0; j < nf; j++) m->node_x[in++] = (kmin + b + fr[j]) * s;
    m->node_x[in++] = kmax * s;
    free(fr);
    m->obs_node = nearest_node(m, m->obs_x);
    if (fabs(m->node_x[m->obs_node] - m->obs_x) > 1e-9 * s)
        return eeh_fail(err, EEH_E_SOLVER, "internal: no rail node at the observation point x = %g m", m->obs_x);
    m->n_seats = 0;
    for (size_t i = 0; i < m->n_nodes; i++)
        if (is_seat(m->node_x[i], s)) m->seat[m->n_seats++].node = i;
    m->obs_seat = nearest_seat(m, m->obs_x, 0.0);
    /* the array's places: the first at the observation point */
    m->n_place = ne;
    for (int e = 0; e < ne; e++) {
        eeh_place *pl = &m->place[e];
        pl->x = e ? m->obs_x + xo[e] : m->obs_x;
        pl->node = e ? nearest_node(m, pl->x) : m->obs_node;
        if (fabs(m->node_x[pl->node] - pl->x) > 1e-9 * s)
            return eeh_fail(err, EEH_E_SOLVER, "internal: no rail node at harvester %d, x = %g m", e + 1, pl->x);
        pl->seat = e ? nearest_seat(m, pl->x, 1e-9 * s) : m->obs_seat;
    }
    return EEH_OK;
}

eeh_status eeh_mesh_number(eeh_model *m, size_t *vstart, eeh_error *err)
{
    const double s = m->p.spacing;
    for (size_t a = 0; a < m->n_att; a++) {
        eeh_attachment *at = &m->att[a];
        at->node = nearest_node(m, at->x);
        if (fabs(m->node_x[at->node] - at->x) > 1e-9 * s)
            return eeh_fail(err, EEH_E_SOLVER, "internal: no rail node at the %s at x = %g m", at->ops->kind, at->x);
        at->seat = nearest_seat(m, at->x, a ? 1e-9 * s : 0.0);
        at->ndof = at->ops->ndof(&m->p);
    }
    size_t dof = 0, k = 0;
    for (size_t i = 0; i < m->n_nodes; i++) {
        m->node_dof[i] = dof;
        dof += 2;
        if (k < m->n_seats && m->seat[k].node == i) {
            eeh_seat *st = &m->seat[k++];
            st->rail_dof = m->node_dof[i];
            for (int l = 0; l < EEH_SUPPORT_LAYERS - 1; l++)
                st->mass_dof[l] = l < m->support.n_mass ? dof++ : EEH_NONE;
        }
        for (size_t a = 0; a < m->n_att; a++) {
            eeh_attachment *at = &m->att[a];
            if (at->node != i) continue;
            at->first_dof = at->ndof ? dof : EEH_NONE;
            dof += at->ndof;
        }
    }
    for (size_t a = 0; a < m->n_att; a++) {
        eeh_attachment *at = &m->att[a];
        at->rail_dof = m->node_dof[at->node];
        at->base_dof = at->seat != EEH_NONE ? eeh_support_base_dof(&m->support, &m->seat[at->seat]) : EEH_NONE;
    }
    for (int e = 0; e < m->n_place; e++) {
        eeh_place *pl = &m->place[e];
        pl->rail_dof = m->node_dof[pl->node];
        pl->base_dof = pl->seat != EEH_NONE ? eeh_support_base_dof(&m->support, &m->seat[pl->seat]) : EEH_NONE;
    }
    *vstart = dof;
    return EEH_OK;
}

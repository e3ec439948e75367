/* contact.c: the wheel-rail contacts (see contact.h). */
#include "model/contact.h"

#include <math.h>
#include <stdlib.h>

#include "linalg/dense.h"
#include "model/model.h"

double eeh_contact_stiffness(const eeh_params *p, double P0, double *G)
{
    *G = p->hertz_G > 0 ? p->hertz_G : 4.57e-8 * pow(p->wheel_radius, -0.149);
    return p->contact_k > 0 ? p->contact_k : 1.5 * cbrt(P0) / *G;
}

int eeh_contact_init(eeh_model *m, const double *offset, int n, size_t dof0, double P0)
{
    free(m->wheel);
    m->wheel = calloc(n > 0 ? (size_t)n : 1, sizeof *m->wheel);
    m->n_wheels = 0;
    if (!m->wheel) return -1;
    m->n_wheels = n;
    m->P0 = P0;
    for (int i = 0; i < n; i++) {
        m->wheel[i].offset = offset[i];
        m->wheel[i].dof = dof0 != EEH_NONE ? dof0 + (size_t)i : EEH_NONE;
        m->wheel[i].load = P0;
    }
    m->law = m->p.contact_law;
    m->kh = eeh_contact_stiffness(&m->p, P0, &m->G);
    return 0;
}

/* ---- geometry ---- */

void eeh_model_contacts(const eeh_model *m, double t, eeh_cgeom g[])
{
    double xf = m->x_front0 + m->speed * t;
    for (int i = 0; i < m->n_wheels; i++) {
        double x = xf - m->wheel[i].offset;
        /* element containing x (binary search) */
        size_t lo = 0, hi = m->n_nodes - 1;
        if (x <= m->node_x[0]) x = m->node_x[0];
        if (x >= m->node_x[hi]) x = m->node_x[hi];
        while (hi - lo > 1) {
            size_t mid = (lo + hi) / 2;
            if (m->node_x[mid] <= x)
                lo = mid;
            else
                hi = mid;
        }
        double h = m->node_x[hi] - m->node_x[lo], xi = (x - m->node_x[lo]) / h;
        double x2 = xi * xi, x3 = x2 * xi;
        g[i].x = x;
        g[i].r = eeh_irreg_at(m->irr, x - m->obs_x);
        g[i].rdof[0] = m->node_dof[lo];
        g[i].rdof[1] = m->node_dof[lo] + 1;
        g[i].rdof[2] = m->node_dof[hi];
        g[i].rdof[3] = m->node_dof[hi] + 1;
        g[i].N[0] = 1 - 3 * x2 + 2 * x3;
        g[i].N[1] = h * (xi - 2 * x2 + x3);
        g[i].N[2] = 3 * x2 - 2 * x3;
        g[i].N[3] = h * (x3 - x2);
    }
}

double eeh_cgeom_dot(const eeh_model *m, const eeh_cgeom *g, size_t wdof, const double *q)
{
    (void)m;
    double s = 0;
    for (int k = 0; k < 4; k++) s += g->N[k] * q[g->rdof[k]];
    if (wdof != EEH_NONE) s -= q[wdof];
    return s;
}

void eeh_cgeom_axpy(const eeh_cgeom *g, size_t wdof, double s, double *y)
{
    for (int k = 0; k < 4; k++) y[g->rdof[k]] += s * g->N[k];
    if (wdof != EEH_NONE) y[wdof] -= s;
}

/* ---- law ---- */

double eeh_contact_force(const eeh_model *m, double d, double *k)
{
    if (d <= 0) {
        *k = 0;
        return 0;
    }
    if (m->law == EEH_CONTACT_LINEAR) {
        *k = m->kh;
        return m->kh * d;
    }
    /* P = (d / G)^1.5, dP/dd = 1.5 (d/G)^0.5 / G */
    double s = sqrt(d / m->G);
    *k = 1.5 * s / m->G;
    return s * s * s;
}

double eeh_contact_tangent0(const eeh_model *m)
{
    return m->law == EEH_CONTACT_LINEAR ? m->kh : 1.5 * cbrt(m->P0) / m->G;
}

double eeh_wheel_force(const eeh_model *m, int i, const eeh_cgeom *g, const double *q, double *k)
{
    size_t wd = m->wheel[i].dof;
    if (wd == EEH_NONE) {
        *k = 0;
        return m->wheel[i].load;
    }
    return eeh_contact_force(m, -eeh_cgeom_dot(m, g, wd, q) - g->r, k);
}

/* ---- the forces of one instant (Newton on the contact flexibility) ---- */

size_t eeh_contact_work_size(int nw) { return (size_t)nw * (size_t)(nw + 1); }

int eeh_contact_solve(const eeh_model *m, const eeh_cgeom *g, const double *ub, const double *F, const int *band,
                      double *P, double *k, double *work)
{
    const int nw = m->n_wheels;
    int any_dof = 0;
    for (int i = 0; i < nw; i++) {
        if (m->wheel[i].dof == EEH_NONE) {
            P[i] = m->wheel[i].load;
            k[i] = 0;
        } else {
            any_dof = 1;
        }
    }
    if (!any_dof) return 0;
    /* the band: row i's entries at band[2i] <= j < band[2i+1]; J's lower
     * and upper bandwidths */
    int bp = nw - 1, bq = nw - 1;
    if (band) {
        bp = bq = 0;
        for (int i = 0; i < nw; i++) {
            if (i - band[2 * i] > bp) bp = i - band[2 * i];
            if (band[2 * i + 1] - 1 - i > bq) bq = band[2 * i + 1] - 1 - i;
        }
    }
    const double tol = 1e-10 * (m->P0 > 0 ? m->P0 : 1.0);
    for (int it = 0; it < 50; it++) {
        double *R = work, *J = work + nw, maxr = 0;
        for (int i = 0; i < nw; i++) {
            int j0 = band ? band[2 * i] : 0, j1 = band ? band[2 * i + 1] : nw;
            double *Ji = J + (size_t)i * nw;
            const double *Fi = F + (size_t)i * nw;
            if (band) /* the band's entries outside the row's: zero */
                for (int j = i - bp > 0 ? i - bp : 0, je = i + bq < nw ? i + bq + 1 : nw; j < je; j++) Ji[j] = 0.0;
            if (m->wheel[i].dof == EEH_NONE) {
                R[i] = 0;
                for (int j = j0; j < j1; j++) Ji[j] = (i == j);
                continue;
            }
            double d = -ub[i] - g[i].r;
            for (int j = j0; j < j1; j++) d -= Fi[j] * P[j];
            double f = eeh_contact_force(m, d, &k[i]);
            R[i] = P[i] - f;
            for (int j = j0; j < j1; j++) Ji[j] = (i == j) + k[i] * Fi[j];
            if (fabs(R[i]) > maxr) maxr = fabs(R[i]);
        }
        if (maxr <= tol) return 0;
        if ((band ? eeh_small_band_solve(nw, bp, bq, J, R) : eeh_small_solve(nw, J, R)) != 0) return -1;
        for (int i = 0; i < nw; i++) P[i] -= R[i];
        if (!(fabs(P[0]) < 1e12)) return -1;
    }
    return -1;
}

/* flex.c: see flex.h. */
#include "solve/flex.h"

int eeh_flex_per_car(const eeh_model *m)
{
    const int nw = m->n_wheels;
    return m->p.cars > 1 && nw % m->p.cars == 0 ? nw / m->p.cars : nw;
}

void eeh_wheel_cols_get(eeh_colcache *cc, const eeh_cgeom *g, size_t wd, eeh_wheel_cols *wc)
{
    for (int l = 0; l < 4; l++) wc->c[l] = g->N[l] != 0.0 ? eeh_colcache_get(cc, g->rdof[l]) : NULL;
    wc->c[4] = wd != EEH_NONE ? eeh_colcache_get(cc, wd) : NULL;
}

double eeh_wheel_cols_dot(const eeh_cgeom *g, const eeh_wheel_cols *wc, const double *x)
{
    double s = 0;
    for (int l = 0; l < 4; l++)
        if (wc->c[l]) s += g->N[l] * eeh_column_dot(wc->c[l], x);
    if (wc->c[4]) s -= eeh_column_dot(wc->c[4], x);
    return s;
}

/* u_i^T A^-1 u_j from the cached columns of wheel j. */
static double flex(const eeh_model *m, const eeh_cgeom *gi, size_t wi, const eeh_cgeom *gj, const eeh_wheel_cols *wc)
{
    double s = 0;
    for (int l = 0; l < 4; l++)
        if (wc->c[l]) s += gj->N[l] * eeh_cgeom_dot(m, gi, wi, wc->c[l]->v);
    if (wc->c[4]) s -= eeh_cgeom_dot(m, gi, wi, wc->c[4]->v);
    return s;
}

/* Whether wheel i's rail DOFs (its element gi) lie in the support of any
 * of wheel j's rail columns wc->c[0..3]. Outside it every entry is below
 * 2^-60 of the column's largest (solve/colcache.h), and so is the
 * flexibility between the wheels: between the cars of a train, metres
 * apart, that flexibility is taken as zero. */
static int reaches(const eeh_cgeom *gi, const eeh_wheel_cols *wc)
{
    for (int l = 0; l < 4; l++) {
        const eeh_column *c = wc->c[l];
        if (!c) continue;
        for (int k = 0; k < 4; k++)
            if (gi->rdof[k] >= c->lo && gi->rdof[k] < c->hi) return 1;
    }
    return 0;
}

/* u_i^T A^-1 u_j for wheels of different cars: flex's rail terms alone, in
 * flex's order, so the same bits. Its other terms are exact zeros: A
 * couples neither the rail to a car (the contact enters through P) nor one
 * car to another, so a rail column is exactly zero at every wheel DOF
 * (its local solve never reaches them) and a wheel column at every DOF
 * outside its car's block (solve/colcache.h). */
static double flex_rail(const eeh_cgeom *gi, const eeh_cgeom *gj, const eeh_wheel_cols *wc)
{
    double s = 0;
    for (int l = 0; l < 4; l++)
        if (wc->c[l]) {
            const double *v = wc->c[l]->v;
            double d = 0;
            for (int k = 0; k < 4; k++) d += gi->N[k] * v[gi->rdof[k]];
            s += gj->N[l] * d;
        }
    return s;
}

/* Wheels run front to back and their elements with them, so the ones
 * beyond the first that does not reach lie farther along the rail. */
void eeh_flex_band(const eeh_model *m, int n, const int *wheel, int per_car, const eeh_cgeom *g, const size_t *wd,
                   const eeh_wheel_cols *wc, double *F, int *band, int *p, int *q)
{
    const int train = per_car < n;
    int bp = 0, bq = 0;
    for (int a = 0; a < n; a++) {
        double *Fa = F + (size_t)a * n;
        int lo = 0, hi = n;
        if (train) { /* the list positions of a's car */
            int car = (wheel ? wheel[a] : a) / per_car;
            for (lo = a; lo > 0 && (wheel ? wheel[lo - 1] : lo - 1) / per_car == car; lo--) {}
            for (hi = a + 1; hi < n && (wheel ? wheel[hi] : hi) / per_car == car; hi++) {}
        }
        for (int c = lo; c < hi; c++) Fa[c] = flex(m, &g[a], wd[a], &g[c], &wc[c]);
        if (train) {
            for (; hi < n && reaches(&g[a], &wc[hi]); hi++) Fa[hi] = flex_rail(&g[a], &g[hi], &wc[hi]);
            for (; lo > 0 && reaches(&g[a], &wc[lo - 1]); lo--) Fa[lo - 1] = flex_rail(&g[a], &g[lo - 1], &wc[lo - 1]);
        }
        band[2 * a] = lo;
        band[2 * a + 1] = hi;
        if (a - lo > bp) bp = a - lo;
        if (hi - 1 - a > bq) bq = hi - 1 - a;
    }
    if (train)
        for (int a = 0; a < n; a++) {
            double *Fa = F + (size_t)a * n;
            for (int c = a - bp > 0 ? a - bp : 0; c < band[2 * a]; c++) Fa[c] = 0.0;
            for (int c = band[2 * a + 1], ce = a + bq < n ? a + bq + 1 : n; c < ce; c++) Fa[c] = 0.0;
        }
    *p = bp;
    *q = bq;
}

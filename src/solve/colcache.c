/* colcache.c: see colcache.h. */
#include "solve/colcache.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int eeh_colcache_init(eeh_colcache *cc, const eeh_profile *pr, size_t cap)
{
    memset(cc, 0, sizeof *cc);
    cc->pr = pr;
    cc->n = pr->n;
    cc->cap = cap;
    cc->slot = malloc((pr->n ? pr->n : 1) * sizeof *cc->slot);
    cc->reach = malloc((pr->n ? pr->n : 1) * sizeof *cc->reach);
    cc->tag = malloc(cap * sizeof *cc->tag);
    cc->used = malloc(cap * sizeof *cc->used);
    cc->cols = malloc(cap * sizeof *cc->cols);
    cc->val = malloc(cap * (pr->n ? pr->n : 1) * sizeof *cc->val);
    if (!cc->slot || !cc->reach || !cc->tag || !cc->used || !cc->cols || !cc->val) {
        eeh_colcache_free(cc);
        return -1;
    }
    eeh_sky_reach(pr, cc->reach);
    eeh_colcache_reset(cc, NULL, NULL);
    return 0;
}

void eeh_colcache_free(eeh_colcache *cc)
{
    free(cc->slot);
    free(cc->reach);
    free(cc->tag);
    free(cc->used);
    free(cc->cols);
    free(cc->val);
    memset(cc, 0, sizeof *cc);
}

void eeh_colcache_reset(eeh_colcache *cc, const double *a, const double *dinv)
{
    cc->a = a;
    cc->dinv = dinv;
    for (size_t i = 0; i < cc->n; i++) cc->slot[i] = -1;
    for (size_t k = 0; k < cc->cap; k++) {
        cc->tag[k] = (size_t)-1;
        cc->used[k] = 0;
    }
    cc->clock = 0;
}

const eeh_column *eeh_colcache_get(eeh_colcache *cc, size_t d)
{
    int s = cc->slot[d];
    if (s >= 0) {
        cc->used[s] = ++cc->clock;
        return &cc->cols[s];
    }
    size_t k = 0;
    for (size_t i = 1; i < cc->cap; i++)
        if (cc->used[i] < cc->used[k]) k = i;
    if (cc->tag[k] != (size_t)-1) cc->slot[cc->tag[k]] = -1;
    double *v = cc->val + k * cc->n;
    eeh_sky_unit_solve(cc->pr, cc->a, cc->dinv, d, cc->reach[d], v);
    cc->solves++;
    /* the support: the column decays along the track (by 1e-4 every ~2.3
     * bays of the default track), so entries below 2^-60 (8.7e-19) of its
     * largest are dropped from the dot products; each dropped term is then
     * below the round-off of the kept ones */
    size_t lo = cc->reach[d], hi = cc->n;
    double big = 0;
    for (size_t i = lo; i < hi; i++)
        if (fabs(v[i]) > big) big = fabs(v[i]);
    double tiny = 0x1p-60 * big;
    while (hi > lo && !(fabs(v[hi - 1]) > tiny)) hi--;
    while (lo < hi && !(fabs(v[lo]) > tiny)) lo++;
    cc->cols[k] = (eeh_column){v, lo, hi};
    cc->tag[k] = d;
    cc->used[k] = ++cc->clock;
    cc->slot[d] = (int)k;
    return &cc->cols[k];
}

double eeh_column_dot(const eeh_column *c, const double *x)
{
    /* four partial sums: a reduction the compiler may not reorder itself */
    const double *v = c->v;
    double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
    size_t i = c->lo;
    for (; i + 4 <= c->hi; i += 4) {
        s0 += v[i] * x[i];
        s1 += v[i + 1] * x[i + 1];
        s2 += v[i + 2] * x[i + 2];
        s3 += v[i + 3] * x[i + 3];
    }
    for (; i < c->hi; i++) s0 += v[i] * x[i];
    return (s0 + s1) + (s2 + s3);
}

/* colcache.c: see colcache.h. */
#include "solve/colcache.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int eeh_colcache_init(eeh_colcache *cc, const eeh_profile *pr, size_t cap)
{
    memset(cc, 0, sizeof *cc);
    cc->cap = cap ? cap : 1;
    cap = cc->cap;
    cc->tag = malloc(cap * sizeof *cc->tag);
    cc->wlo = calloc(cap, sizeof *cc->wlo);
    cc->whi = calloc(cap, sizeof *cc->whi);
    cc->prev = malloc(cap * sizeof *cc->prev);
    cc->next = malloc(cap * sizeof *cc->next);
    cc->cols = malloc(cap * sizeof *cc->cols);
    if (!cc->tag || !cc->wlo || !cc->whi || !cc->prev || !cc->next || !cc->cols) {
        eeh_colcache_free(cc);
        return -1;
    }
    for (size_t k = 0; k < cap; k++) cc->tag[k] = (size_t)-1;
    return eeh_colcache_rebind(cc, pr);
}

void eeh_colcache_free(eeh_colcache *cc)
{
    free(cc->slot);
    free(cc->reach);
    free(cc->tag);
    free(cc->wlo);
    free(cc->whi);
    free(cc->prev);
    free(cc->next);
    free(cc->cols);
    free(cc->val);
    memset(cc, 0, sizeof *cc);
}

/* every slot free, in index order from the least recently used end (the
 * order a scan for the oldest slot would pick them in) */
static void drop_all(eeh_colcache *cc)
{
    const int cap = (int)cc->cap;
    for (int k = 0; k < cap; k++) {
        if (cc->tag[k] != (size_t)-1) cc->slot[cc->tag[k]] = -1;
        cc->tag[k] = (size_t)-1;
        cc->prev[k] = k - 1;
        cc->next[k] = k + 1 < cap ? k + 1 : -1;
    }
    cc->lru = 0;
    cc->mru = cap - 1;
}

void eeh_colcache_reset(eeh_colcache *cc, const double *a, const double *dinv)
{
    cc->a = a;
    cc->dinv = dinv;
    drop_all(cc);
}

int eeh_colcache_rebind(eeh_colcache *cc, const eeh_profile *pr)
{
    const size_t n = pr->n ? pr->n : 1, cap = cc->cap;
    if (cc->slot) drop_all(cc); /* slot[] all -1 again */
    /* the values back to zero where the columns wrote them (with the old stride) */
    for (size_t k = 0; k < cap; k++) {
        if (cc->val && cc->whi[k] > cc->wlo[k])
            memset(cc->val + k * cc->n + cc->wlo[k], 0, (cc->whi[k] - cc->wlo[k]) * sizeof *cc->val);
        cc->wlo[k] = cc->whi[k] = 0;
    }
    /* room to grow: a window's DOF count varies by a few bays between moves */
    size_t room = n + n / 8;
    if (n > cc->n_room) {
        int *slot = realloc(cc->slot, room * sizeof *slot);
        if (slot) cc->slot = slot;
        size_t *reach = realloc(cc->reach, room * sizeof *reach);
        if (reach) cc->reach = reach;
        if (!slot || !reach) {
            eeh_colcache_free(cc);
            return -1;
        }
        for (size_t i = cc->n_room; i < room; i++) cc->slot[i] = -1;
        cc->n_room = room;
    }
    if (cap * n > cc->val_room) {
        free(cc->val);
        cc->val = calloc(cap * room, sizeof *cc->val);
        if (!cc->val) {
            eeh_colcache_free(cc);
            return -1;
        }
        cc->val_room = cap * room;
    }
    cc->pr = pr;
    cc->n = pr->n;
    eeh_sky_reach(pr, cc->reach);
    eeh_colcache_reset(cc, NULL, NULL);
    return 0;
}

/* c = A^-1 e_d, c zero on entry: forward L y = e_d from row d, y scaled by
 * D^-1, backward L^T c = y. An entry of either sweep is set to zero when it
 * is at or below 2^-64 of the column's scale, measured in the units the
 * factor itself sets (|c_j| / sqrt(D_j), which a diagonal rescaling of A,
 * e.g. metres against radians, changes by one common factor): against y_d
 * = 1 forward, against the largest scaled y backward. A row (forward) or
 * column (backward) that meets only zeros is skipped. [*lo, *hi): the rows
 * written. */
static void local_solve(const eeh_profile *pr, const double *a, const double *dinv, size_t d, double *c, size_t *lo,
                        size_t *hi)
{
    const size_t n = pr->n, *first = pr->first, *ptr = pr->ptr;
    const double t2 = 0x1p-128; /* (2^-64)^2: the tests compare squares */
    c[d] = 1.0;
    const double fref = t2 * dinv[d];
    size_t last = d; /* last nonzero row */
    for (size_t j = d + 1; j < n; j++) {
        size_t f = first[j];
        if (f > last) continue; /* its profile holds only zeros */
        const double *col = a + ptr[j] - f;
        double s = 0;
        for (size_t i = f > d ? f : d; i <= last; i++) s += col[i] * c[i];
        if (s * s * dinv[j] > fref) {
            c[j] = -s;
            last = j;
        }
    }
    double big = 0;
    for (size_t j = d; j <= last; j++) {
        c[j] *= dinv[j];
        double e = c[j] * c[j] / dinv[j];
        if (e > big) big = e;
    }
    const double bref = t2 * big;
    size_t low = d; /* lowest row any processed column reaches */
    for (size_t j = last + 1; j-- > 0;) {
        if (j < low) break; /* nothing reached row j or below */
        double cj = c[j];
        if (!(cj * cj > bref * dinv[j])) {
            c[j] = 0.0;
            continue;
        }
        size_t f = first[j];
        const double *col = a + ptr[j] - f;
        for (size_t i = f; i < j; i++) c[i] -= col[i] * cj;
        if (f < low) low = f;
    }
    *lo = low;
    *hi = last + 1;
}

/* slot k to the most recently used end of the list */
static void touch(eeh_colcache *cc, int k)
{
    if (cc->mru == k) return;
    int p = cc->prev[k], q = cc->next[k]; /* q >= 0: k is not the last */
    if (p >= 0)
        cc->next[p] = q;
    else
        cc->lru = q;
    cc->prev[q] = p;
    cc->prev[k] = cc->mru;
    cc->next[k] = -1;
    cc->next[cc->mru] = k;
    cc->mru = k;
}

const eeh_column *eeh_colcache_get(eeh_colcache *cc, size_t d)
{
    int s = cc->slot[d];
    if (s >= 0) {
        touch(cc, s);
        return &cc->cols[s];
    }
    int k = cc->lru;
    if (cc->tag[k] != (size_t)-1) cc->slot[cc->tag[k]] = -1;
    double *v = cc->val + (size_t)k * cc->n;
    memset(v + cc->wlo[k], 0, (cc->whi[k] - cc->wlo[k]) * sizeof *v);
    size_t wlo, whi;
    local_solve(cc->pr, cc->a, cc->dinv, d, v, &wlo, &whi);
    cc->wlo[k] = wlo;
    cc->whi[k] = whi;
    cc->solves++;
    /* the support: the column decays along the track (by 1e-4 every ~2.3
     * bays of the default track), so entries below 2^-60 (8.7e-19) of its
     * largest are dropped from the dot products; each dropped term is then
     * below the round-off of the kept ones */
    size_t lo = wlo > cc->reach[d] ? wlo : cc->reach[d], hi = whi;
    double big = 0;
    for (size_t i = lo; i < hi; i++)
        if (fabs(v[i]) > big) big = fabs(v[i]);
    double tiny = 0x1p-60 * big;
    while (hi > lo && !(fabs(v[hi - 1]) > tiny)) hi--;
    while (lo < hi && !(fabs(v[lo]) > tiny)) lo++;
    cc->cols[k] = (eeh_column){v, lo, hi};
    cc->tag[k] = d;
    touch(cc, k);
    cc->slot[d] = k;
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

/* colcache.h: cached columns of the inverse of a factored matrix (internal).
 *
 * The contact flexibility needs A^-1 u_j for the few DOFs under the wheels
 * (model/contact.h); a wheel stays on one rail element for ~10 Newmark
 * steps and the next element shares two DOFs with it, so a column is solved
 * once and reused while it is under a wheel. Lookup is direct (a slot index
 * per DOF), eviction least recently used (an intrusive list: O(1) per
 * lookup, whatever the capacity; a train's 32 wheels need 320 slots). Each
 * column also records its
 * support [lo, hi): exactly zero outside for a wheel DOF (its column lives in
 * the vehicle block), below 2^-60 of its largest entry for a rail DOF (the
 * columns decay along the track), so dot products skip the rest.
 *
 * A column is solved locally: the two sweeps flush entries below 2^-64 of
 * the column's scale to zero as they are formed and skip the rows and
 * columns that then meet only zeros, so a rail column costs its support
 * (~220 rows of the default track, ~2.3 bays each way to 1e-4) instead of
 * the whole track; every flushed entry lies 16x below the support's cut,
 * and the column matches the full solve (eeh_sky_unit_solve) to ~2^-64 of
 * its largest entry (tests/solve/test_colcache.c). Only the range the
 * slot's previous column touched is cleared.
 *
 * The storage outlives a factor: a new factor of the same matrix pattern
 * (eeh_colcache_reset) or of another one, e.g. the sliding window's system
 * after a move (eeh_colcache_rebind), keeps the cap x n values and clears
 * only the rows the cached columns wrote (an 8-car window has ~3800 DOFs:
 * 10 MB of values, re-allocated and zeroed on each of ~350 moves before). */
#ifndef EEH_SOLVE_COLCACHE_H
#define EEH_SOLVE_COLCACHE_H

#include <stddef.h>

#include "linalg/skyline.h"

typedef struct eeh_column {
    const double *v;   /* n values of A^-1 e_d */
    size_t lo, hi;     /* |v[i]| <= 2^-60 max |v| outside [lo, hi) */
} eeh_column;

typedef struct eeh_colcache {
    const eeh_profile *pr;
    const double *a, *dinv; /* the factor (eeh_sky_factor_inv) */
    size_t n, cap;
    int *slot;              /* n_room: slot of DOF d, -1 when not cached (every entry) */
    size_t *tag;            /* cap: DOF held by each slot, (size_t)-1 = free */
    size_t *wlo, *whi;      /* cap: rows each slot's values may be nonzero in (the rest is 0) */
    int *prev, *next;       /* cap: the slots in order of use, least recent first (-1: none) */
    int lru, mru;           /* the list's ends */
    size_t *reach;          /* n_room: eeh_sky_reach (first n) */
    eeh_column *cols;       /* cap */
    double *val;            /* val_room: slot k's n values from k n, zero outside [wlo, whi) */
    size_t n_room, val_room; /* allocated entries of slot/reach and of val */
    size_t solves;          /* columns solved so far (statistics) */
} eeh_colcache;

/* Room for cap columns (cap >= the columns in use at once). 0 or -1. */
int eeh_colcache_init(eeh_colcache *cc, const eeh_profile *pr, size_t cap);
void eeh_colcache_free(eeh_colcache *cc);
/* Use a new factor (a, dinv) on the same profile; every cached column is dropped. */
void eeh_colcache_reset(eeh_colcache *cc, const double *a, const double *dinv);
/* Use another profile (same capacity), the storage kept where it fits:
 * every cached column is dropped and the cache is then as eeh_colcache_init
 * leaves it; eeh_colcache_reset gives it the factor. 0, or -1 out of memory
 * (the cache is then freed). */
int eeh_colcache_rebind(eeh_colcache *cc, const eeh_profile *pr);
/* Column d of A^-1, solved on first use. Valid until cap other columns have
 * been asked for, or the next reset. */
const eeh_column *eeh_colcache_get(eeh_colcache *cc, size_t d);
/* c . x over the column's nonzero range */
double eeh_column_dot(const eeh_column *c, const double *x);

#endif

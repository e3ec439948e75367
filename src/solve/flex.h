/* flex.h: the contact flexibility u_i^T A^-1 u_j of the wheels from cached
 * columns of A^-1 (internal; solve/colcache.h, model/contact.h).
 *
 * u_i touches five DOFs, the rail element under wheel i and the wheel, so
 * A^-1 u_i is five cached columns. Newmark (A = A0, its contact Newton) and
 * CVODE (A = M + g C + g^2 K, its contact Woodbury update) both need the
 * matrix of u_i^T A^-1 u_j over their wheels; for a train it is banded:
 * the wheels of one car always, between cars only while the other wheel's
 * rail columns reach (beyond, every entry is below 2^-60 of the columns'
 * largest and is taken as zero), so its cost is linear in the train. */
#ifndef EEH_SOLVE_FLEX_H
#define EEH_SOLVE_FLEX_H

#include <stddef.h>

#include "model/model.h"
#include "solve/colcache.h"

typedef struct eeh_wheel_cols {
    const eeh_column *c[5]; /* rail DOFs of the element (NULL where N = 0), then the wheel (NULL: none) */
} eeh_wheel_cols;

/* Wheels of one car of m's train (vehicle.cars), m->n_wheels for one car. */
int eeh_flex_per_car(const eeh_model *m);

/* The five columns of wheel i (geometry g, wheel DOF wd or EEH_NONE) from cc. */
void eeh_wheel_cols_get(eeh_colcache *cc, const eeh_cgeom *g, size_t wd, eeh_wheel_cols *wc);

/* (A^-1 u_i) . x = sum_l N_il (A^-1 e_rdof) . x - (A^-1 e_wheel) . x from the columns. */
double eeh_wheel_cols_dot(const eeh_cgeom *g, const eeh_wheel_cols *wc, const double *x);

/* F = U^T A^-1 U (row-major n x n) over n wheels, given per wheel a = 0..n-1
 * of the list: geometry g[a], wheel DOF wd[a], columns wc[a]; wheel[a] its
 * index in the model (NULL: a), ascending (front to back), per_car the
 * wheels of one car (n or more: one car). Row a is formed at
 * band[2a] <= c < band[2a+1]: one car, every entry (band [0, n), *p = *q =
 * n - 1); a train, the wheels of a's car, then outwards from them those of
 * other cars while their rail columns reach wheel a, stopping at the first
 * that does not. *p, *q: the lower and upper bandwidths; F's entries
 * within them but outside a row's band are set to 0 (what
 * eeh_small_band_solve reads). A one-car F is bit for bit the dense one. */
void eeh_flex_band(const eeh_model *m, int n, const int *wheel, int per_car, const eeh_cgeom *g, const size_t *wd,
                   const eeh_wheel_cols *wc, double *F, int *band, int *p, int *q);

#endif

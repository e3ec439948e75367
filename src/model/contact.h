/* contact.h: the wheel-rail contacts of a model, in one place (internal):
 * the wheels, where each touches the rail at an instant (the rail element
 * under it, its Hermite shape functions and the irregularity there), the
 * contact law (linear or Hertz) and the Newton solve for the forces of one
 * instant that the integrators and the static solve share.
 *
 * The Newton solve. Within a step the displacement is affine in the contact
 * forces:
 *     q(P) = q_b + sum_j w_j P_j,   w_j = s A^-1 u_j,
 * so the compressions are d_i(P) = -(u_i^T q_b + sum_j F_ij P_j) - r_i with
 * the small flexibility matrix F_ij = u_i^T w_j. Solving P_i = law(d_i(P))
 * by Newton on these n_w unknowns handles loss of contact and the nonlinear
 * Hertz law exactly, with one solve with A per wheel per step. */
#ifndef EEH_MODEL_CONTACT_H
#define EEH_MODEL_CONTACT_H

#include <stddef.h>

#include "eeh/params.h"

struct eeh_model;

/* One wheel (or constant moving load). */
typedef struct eeh_wheel {
    double offset;     /* m, distance behind the front wheel */
    size_t dof;        /* wheel DOF, or EEH_NONE for a constant moving load */
    double load;       /* N, the constant load (dof == EEH_NONE) */
} eeh_wheel;

/* Where a wheel touches the rail at one instant: u^T q = z_rail(x) - z_wheel. */
typedef struct eeh_cgeom {
    double x;          /* m, track position */
    double r;          /* m, irregularity under the wheel */
    size_t rdof[4];    /* rail DOFs of the element (w1, t1, w2, t2) */
    double N[4];       /* Hermite shape functions at x */
} eeh_cgeom;

/* Linear contact stiffness k_h (N/m) at the static load P0 (given, or
 * 1.5 P0^(1/3) / G); *G the Hertz constant (m/N^(2/3)). */
double eeh_contact_stiffness(const eeh_params *p, double P0, double *G);
/* The model's n wheels (m->wheel, m->n_wheels; freed by eeh_model_destroy):
 * wheel i at offset[i] behind the front wheel on DOF dof0 + i, or constant
 * moving loads of P0 when dof0 = EEH_NONE; the law of m->p at the static
 * wheel load P0 (m->law, m->kh, m->G, m->P0). 0, or -1 out of memory. */
int eeh_contact_init(struct eeh_model *m, const double *offset, int n, size_t dof0, double P0);

/* Contact geometry of every wheel at time t (g: m->n_wheels entries). */
void eeh_model_contacts(const struct eeh_model *m, double t, eeh_cgeom g[]);
/* u_i^T q = rail displacement under wheel i minus wheel displacement. */
double eeh_cgeom_dot(const struct eeh_model *m, const eeh_cgeom *g, size_t wheel_dof, const double *q);
/* y += s u_i */
void eeh_cgeom_axpy(const eeh_cgeom *g, size_t wheel_dof, double s, double *y);

/* Contact law: force (N, >= 0) and tangent stiffness (N/m) at compression d (m). */
double eeh_contact_force(const struct eeh_model *m, double d, double *k);
/* The law's tangent (N/m) at the static wheel load: the start of a Newton
 * iteration from the unloaded state. */
double eeh_contact_tangent0(const struct eeh_model *m);
/* Force (N) and tangent stiffness (N/m) of wheel i at state q, contact g:
 * the law at the compression -u_i^T q - r, or the prescribed load of a
 * constant moving load (k = 0). */
double eeh_wheel_force(const struct eeh_model *m, int i, const eeh_cgeom *g, const double *q, double *k);

/* Doubles of scratch eeh_contact_solve needs for nw wheels. */
size_t eeh_contact_work_size(int nw);
/* ub[i] = u_i^T q_b, F row-major n_w x n_w. P holds the previous forces on
 * entry (start of the iteration) and the solution on exit; k the tangents.
 * Constant loads (no wheel DOF) keep their prescribed P. work: scratch of
 * eeh_contact_work_size(m->n_wheels) doubles. Returns 0, or -1 if Newton did
 * not converge.
 * band NULL: F dense, Newton steps by dense elimination (partial pivoting).
 * Else F is banded (a train: the flexibility between wheels whose columns do
 * not reach each other is dropped, solve/newmark.c): row i's entries are
 * F[i n_w + j] for band[2i] <= j < band[2i+1] (a range holding i), the rest
 * is zero and not read, and Newton steps by banded elimination
 * (eeh_small_band_solve): O(n_w b^2) per iteration for a bandwidth b
 * instead of O(n_w^3). Both solve the same equations; the iterates differ
 * by the eliminations' round-off, and the converged forces meet the same
 * residual test (tests/model/test_contact.c: band = dense on 3 cars). */
int eeh_contact_solve(const struct eeh_model *m, const eeh_cgeom *g, const double *ub, const double *F,
                      const int *band, double *P, double *k, double *work);

#endif

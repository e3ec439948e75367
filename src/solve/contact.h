/* contact.h: the wheel-rail forces of one instant from the contact
 * flexibility (internal, shared by the integrators and the static solve).
 *
 * Within a step the displacement is affine in the contact forces:
 *     q(P) = q_b + sum_j w_j P_j,   w_j = s A^-1 u_j,
 * so the compressions are d_i(P) = -(u_i^T q_b + sum_j F_ij P_j) - r_i with
 * the small flexibility matrix F_ij = u_i^T w_j. Solving P_i = law(d_i(P))
 * by Newton on these n_w unknowns handles loss of contact and the nonlinear
 * Hertz law exactly, with one solve with A per wheel per step. */
#ifndef EEH_SOLVE_CONTACT_H
#define EEH_SOLVE_CONTACT_H

#include "model/model.h"

/* ub[i] = u_i^T q_b, F row-major n_w x n_w. P holds the previous forces on
 * entry (start of the iteration) and the solution on exit; k the tangents.
 * Constant loads (no wheel DOF) keep their prescribed P. Returns 0, or -1 if
 * Newton did not converge. */
int eeh_contact_solve(const eeh_model *m, const eeh_cgeom *g, const double *ub, const double *F, double *P,
                      double *k);

/* Solve the small dense n x n system J x = b in place on b (Gaussian
 * elimination with partial pivoting; J is overwritten). Returns -1 if
 * singular. */
int eeh_small_solve(int n, double *J, double *b);

#endif

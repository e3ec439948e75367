/* dense.h: small dense linear systems (the contact Newton of
 * model/contact.c, the contact Woodbury update of solve/cvode.c). A leaf
 * like skyline.h. */
#ifndef EEH_LINALG_DENSE_H
#define EEH_LINALG_DENSE_H

/* Solve the small dense n x n system J x = b in place on b (Gaussian
 * elimination with partial pivoting; J, row-major, is overwritten).
 * Returns -1 if singular. */
int eeh_small_solve(int n, double *J, double *b);

/* The same for a banded J: J_rc = 0 unless -p <= c - r <= q (row-major n x
 * n storage; only the band is read or written, and every band entry must
 * be set, zeros included). Elimination without pivoting, so O(n p q): for
 * the contact Newton of a train, J = I + diag(k) F with F symmetric
 * positive definite and k >= 0, i.e. diagonally similar to an SPD matrix
 * (k > 0) or with unit rows (k = 0): its pivots are those of the SPD one
 * (>= 1), no pivoting needed. Returns -1 on a zero pivot. */
int eeh_small_band_solve(int n, int p, int q, double *J, double *b);

#endif

/* lapack.h: the LAPACK routines libeeh calls (Fortran ABI, hidden string
 * lengths last). LAPACK is linked in CMakeLists.txt. */
#ifndef EEH_MODEL_LAPACK_H
#define EEH_MODEL_LAPACK_H

#include <stddef.h>

/* Generalised symmetric-definite eigenproblem A x = lambda B x (itype 1);
 * jobz "N" = values only, "V" = vectors too (into a, B-orthonormal). */
extern void dsygv_(const int *itype, const char *jobz, const char *uplo, const int *n, double *a, const int *lda,
                   double *b, const int *ldb, double *w, double *work, const int *lwork, int *info, size_t ljobz,
                   size_t luplo);

/* Symmetric eigenproblem A x = lambda x (a: n x n, column-major, upper
 * triangle used with uplo "U"); w ascending; jobz "V": the orthonormal
 * eigenvectors into a's columns (a calibration's sensitivity, J^T J). */
extern void dsyev_(const char *jobz, const char *uplo, const int *n, double *a, const int *lda, double *w, double *work,
                   const int *lwork, int *info, size_t ljobz, size_t luplo);
/* General eigenproblem A x = lambda x (values only with jobvl = jobvr = "N"). */
extern void dgeev_(const char *jobvl, const char *jobvr, const int *n, double *a, const int *lda, double *wr,
                   double *wi, double *vl, const int *ldvl, double *vr, const int *ldvr, double *work,
                   const int *lwork, int *info, size_t ljobvl, size_t ljobvr);
/* Solve A X = B by LU with partial pivoting (A overwritten by its factors). */
extern void dgesv_(const int *n, const int *nrhs, double *a, const int *lda, int *ipiv, double *b, const int *ldb,
                   int *info);

#endif

/* testutil.h: small helpers shared by the physics tests (header-only).
 *
 * - SET(p, key, value): set a parameter through the registry (the only way
 *   keys are parsed and checked), failing the test on a refusal;
 * - eeht_dense: a skyline matrix of the model densified (column-major n x n);
 * - eeht_gauss_solve: dense Gaussian elimination with partial pivoting, an
 *   independent check of the skyline LDL^T;
 * - eeht_eig: LAPACK dsygv (K x = lambda M x);
 * - eeht_rel_diff: the largest difference of two vectors relative to the largest entry;
 * - eeht_same_summary: two summaries equal figure for figure, bit for bit;
 * - eeht_run_suite: the main() boilerplate of one Check suite.
 * Physics tests state their reference and tolerance next to each assertion. */
#ifndef EEH_TESTUTIL_H
#define EEH_TESTUTIL_H

#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "eeh/params.h"
#include "eeh/sim.h"
#include "model/model.h"

#define EEHT_PI 3.14159265358979323846

#define SET(p, key, value)                                                                  \
    do {                                                                                    \
        eeh_error e_ = {0};                                                                 \
        ck_assert_msg(eeh_params_set((p), (key), (value), &e_) == EEH_OK, "%s", e_.msg);   \
    } while (0)

/* Dense column-major copy of a matrix stored on the model's profile. */
static inline double *eeht_dense(const eeh_model *m, const double *A)
{
    size_t n = m->n;
    double *D = calloc(n * n, sizeof *D);
    ck_assert_ptr_nonnull(D);
    for (size_t j = 0; j < n; j++)
        for (size_t i = m->prof.first[j]; i <= j; i++) {
            double v = A[m->prof.ptr[j] + (i - m->prof.first[j])];
            D[i + j * n] = v;
            D[j + i * n] = v;
        }
    return D;
}

/* Solve A x = b (A column-major n x n, destroyed; b overwritten by x).
 * Returns -1 for a singular matrix. */
static inline int eeht_gauss_solve(size_t n, double *A, double *b)
{
    for (size_t c = 0; c < n; c++) {
        size_t piv = c;
        for (size_t r = c + 1; r < n; r++)
            if (fabs(A[r + c * n]) > fabs(A[piv + c * n])) piv = r;
        if (A[piv + c * n] == 0.0) return -1;
        if (piv != c) {
            for (size_t k = 0; k < n; k++) {
                double t = A[c + k * n];
                A[c + k * n] = A[piv + k * n];
                A[piv + k * n] = t;
            }
            double t = b[c];
            b[c] = b[piv];
            b[piv] = t;
        }
        for (size_t r = c + 1; r < n; r++) {
            double f = A[r + c * n] / A[c + c * n];
            if (f == 0.0) continue;
            for (size_t k = c; k < n; k++) A[r + k * n] -= f * A[c + k * n];
            b[r] -= f * b[c];
        }
    }
    for (size_t r = n; r-- > 0;) {
        double s = b[r];
        for (size_t k = r + 1; k < n; k++) s -= A[r + k * n] * b[k];
        b[r] = s / A[r + r * n];
    }
    return 0;
}

/* LAPACK (Fortran ABI, hidden string lengths last). */
void dsygv_(const int *itype, const char *jobz, const char *uplo, const int *n, double *a, const int *lda,
            double *b, const int *ldb, double *w, double *work, const int *lwork, int *info, size_t ljobz,
            size_t luplo);

/* Generalised symmetric eigenproblem K x = lambda M x (column-major n x n):
 * eigenvalues ascending in lam; K is overwritten by the M-orthonormal
 * eigenvectors (column j = mode j); M by its Cholesky factor. */
static inline int eeht_eig(int n, double *K, double *M, double *lam)
{
    int itype = 1, lwork = 64 * n, info = 0;
    double *work = malloc((size_t)lwork * sizeof *work);
    if (!work) return -1;
    dsygv_(&itype, "V", "U", &n, K, &n, M, &n, lam, work, &lwork, &info, 1, 1);
    free(work);
    return info;
}

/* Parameters of the track-only default: no harvester, no irregularity. */
static inline void eeht_params_track(eeh_params *p)
{
    eeh_params_default(p);
    SET(p, "eeh.mount", "none");
    SET(p, "irregularity.kind", "none");
}

/* max |x - ref| over n entries, relative to max |ref| (0 when both are 0). */
static inline double eeht_rel_diff(size_t n, const double *x, const double *ref)
{
    double big = 0, diff = 0;
    for (size_t i = 0; i < n; i++) {
        big = fmax(big, fabs(ref[i]));
        diff = fmax(diff, fabs(x[i] - ref[i]));
    }
    return diff > 0 ? diff / big : 0;
}

/* Every figure of the summary table of a and b the same bit for bit (NAN
 * = NAN; wall_time aside); what names the comparison in a failure. */
static inline void eeht_same_summary(const eeh_summary *a, const eeh_summary *b, const char *what)
{
    size_t n;
    const eeh_summary_info *t = eeh_summary_table(&n);
    for (size_t i = 0; i < n; i++) {
        if (!strcmp(t[i].name, "wall_time")) continue;
        double x = *(const double *)((const char *)a + t[i].offset), y = *(const double *)((const char *)b + t[i].offset);
        ck_assert_msg((isnan(x) && isnan(y)) || x == y, "%s: %s %.17g vs %.17g", what, t[i].name, x, y);
    }
}

static inline int eeht_run_suite(Suite *s)
{
    SRunner *sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    int failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed ? EXIT_FAILURE : EXIT_SUCCESS;
}

#endif

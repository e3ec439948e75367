/* skyline.c: profile LDL^T (the column-reduction form of Bathe's COLSOL). */
#include "solve/skyline.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int eeh_profile_init(eeh_profile *pr, size_t n, const size_t *first)
{
    pr->n = n;
    pr->first = malloc(n * sizeof *pr->first);
    pr->ptr = malloc((n + 1) * sizeof *pr->ptr);
    if (!pr->first || !pr->ptr) {
        eeh_profile_free(pr);
        return -1;
    }
    pr->ptr[0] = 0;
    for (size_t j = 0; j < n; j++) {
        pr->first[j] = first[j] <= j ? first[j] : j;
        pr->ptr[j + 1] = pr->ptr[j] + (j - pr->first[j] + 1);
    }
    pr->nnz = pr->ptr[n];
    return 0;
}

void eeh_profile_free(eeh_profile *pr)
{
    free(pr->first);
    free(pr->ptr);
    pr->first = NULL;
    pr->ptr = NULL;
    pr->n = pr->nnz = 0;
}

double *eeh_sky_at(const eeh_profile *pr, double *values, size_t i, size_t j)
{
    if (i > j) {
        size_t t = i;
        i = j;
        j = t;
    }
    if (j >= pr->n || i < pr->first[j]) return NULL;
    return &values[pr->ptr[j] + (i - pr->first[j])];
}

void eeh_sky_muladd(const eeh_profile *pr, const double *a, double s, const double *x, double *y)
{
    for (size_t j = 0; j < pr->n; j++) {
        const double *col = a + pr->ptr[j];
        size_t f = pr->first[j];
        double xj = s * x[j], acc = 0.0;
        for (size_t i = f; i < j; i++) {
            double aij = col[i - f];
            y[i] += aij * xj;
            acc += aij * x[i];
        }
        y[j] += col[j - f] * xj + s * acc;
    }
}

void eeh_sky_sub2(const eeh_profile *pr, const double *a, const double *x, const double *b, const double *z,
                  double *y)
{
    for (size_t j = 0; j < pr->n; j++) {
        const double *ca = a + pr->ptr[j], *cb = b + pr->ptr[j];
        size_t f = pr->first[j];
        double xj = x[j], zj = z[j], acc = 0.0;
        for (size_t i = f; i < j; i++) {
            double aij = ca[i - f], bij = cb[i - f];
            y[i] -= aij * xj + bij * zj;
            acc += aij * x[i] + bij * z[i];
        }
        y[j] -= ca[j - f] * xj + cb[j - f] * zj + acc;
    }
}

void eeh_sky_mul(const eeh_profile *pr, const double *a, const double *x, double *y)
{
    memset(y, 0, pr->n * sizeof *y);
    eeh_sky_muladd(pr, a, 1.0, x, y);
}

size_t eeh_sky_factor(const eeh_profile *pr, double *a)
{
    for (size_t j = 0; j < pr->n; j++) {
        double *colj = a + pr->ptr[j];
        size_t fj = pr->first[j];
        /* g_ij = a_ij - sum_k l_ki g_kj  for rows i of column j */
        for (size_t i = fj; i < j; i++) {
            const double *coli = a + pr->ptr[i];
            size_t fi = pr->first[i];
            size_t k0 = fi > fj ? fi : fj;
            double s = 0.0;
            for (size_t k = k0; k < i; k++) s += coli[k - fi] * colj[k - fj];
            colj[i - fj] -= s;
        }
        double d = colj[j - fj];
        for (size_t i = fj; i < j; i++) {
            double g = colj[i - fj];
            double l = g / a[pr->ptr[i] + (i - pr->first[i])];
            colj[i - fj] = l;
            d -= l * g;
        }
        if (d == 0.0 || !isfinite(d)) return j + 1;
        colj[j - fj] = d;
    }
    return 0;
}

void eeh_sky_solve(const eeh_profile *pr, const double *a, double *b)
{
    size_t n = pr->n;
    for (size_t j = 0; j < n; j++) {
        const double *col = a + pr->ptr[j];
        size_t f = pr->first[j];
        double s = 0.0;
        for (size_t i = f; i < j; i++) s += col[i - f] * b[i];
        b[j] -= s;
    }
    for (size_t j = 0; j < n; j++) b[j] /= a[pr->ptr[j] + (j - pr->first[j])];
    for (size_t j = n; j-- > 0;) {
        const double *col = a + pr->ptr[j];
        size_t f = pr->first[j];
        double bj = b[j];
        for (size_t i = f; i < j; i++) b[i] -= col[i - f] * bj;
    }
}

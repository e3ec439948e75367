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

int eeh_sky_rows_init(eeh_sky_rows *rw, const eeh_profile *pr)
{
    size_t n = pr->n;
    rw->n = n;
    rw->lo = malloc((n ? n : 1) * sizeof *rw->lo);
    rw->hi = malloc((n ? n : 1) * sizeof *rw->hi);
    rw->ptr = malloc((n + 1) * sizeof *rw->ptr);
    if (!rw->lo || !rw->hi || !rw->ptr) {
        eeh_sky_rows_free(rw);
        return -1;
    }
    for (size_t j = 0; j < n; j++) {
        rw->lo[j] = pr->first[j];
        rw->hi[j] = j;
    }
    for (size_t i = 0; i < n; i++)
        for (size_t r = pr->first[i]; r < i; r++)
            if (rw->hi[r] < i) rw->hi[r] = i;
    rw->ptr[0] = 0;
    for (size_t j = 0; j < n; j++) rw->ptr[j + 1] = rw->ptr[j] + (rw->hi[j] - rw->lo[j] + 1);
    rw->nnz = rw->ptr[n];
    return 0;
}

void eeh_sky_rows_free(eeh_sky_rows *rw)
{
    free(rw->lo);
    free(rw->hi);
    free(rw->ptr);
    memset(rw, 0, sizeof *rw);
}

void eeh_sky_rows_fill(const eeh_sky_rows *rw, const eeh_profile *pr, const double *a, double *out)
{
    memset(out, 0, rw->nnz * sizeof *out);
    for (size_t i = 0; i < pr->n; i++) {
        const double *col = a + pr->ptr[i];
        for (size_t r = pr->first[i]; r <= i; r++) {
            double v = col[r - pr->first[i]];
            out[rw->ptr[r] + (i - rw->lo[r])] = v; /* (r, i) in row r */
            out[rw->ptr[i] + (r - rw->lo[i])] = v; /* (i, r) in row i */
        }
    }
}

void eeh_sky_rows_lin2(const eeh_sky_rows *rw, const double *A, double sa, const double *x, const double *B, double sb,
                       const double *z, const double *y0, double *y)
{
    for (size_t j = 0; j < rw->n; j++) {
        size_t lo = rw->lo[j], len = rw->hi[j] - lo + 1;
        const double *ar = A + rw->ptr[j], *br = B + rw->ptr[j], *xx = x + lo, *zz = z + lo;
        double a0 = 0, a1 = 0, b0 = 0, b1 = 0;
        size_t i = 0;
        for (; i + 2 <= len; i += 2) {
            a0 += ar[i] * xx[i];
            a1 += ar[i + 1] * xx[i + 1];
            b0 += br[i] * zz[i];
            b1 += br[i + 1] * zz[i + 1];
        }
        if (i < len) {
            a0 += ar[i] * xx[i];
            b0 += br[i] * zz[i];
        }
        y[j] = (y0 ? y0[j] : 0.0) + (sa * (a0 + a1) + sb * (b0 + b1));
    }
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

/* The triangular solves are bound by the latency of their recurrence (each
 * solved value feeds the next column), not by flops: the last two solved
 * values are kept in registers (p1, p2 forward; c0, c1 backward) and the
 * products with them applied last, so the chain through one column is one
 * multiply and one subtract, never a store and reload; the pivots are
 * applied in a separate (vectorisable) pass between the two sweeps, as
 * multiplications by precomputed reciprocals when given.
 * Forward: w = L^-1 b for columns j0..n-1 (b[j] = 0 assumed for j < j0). */
static void forward(const eeh_profile *pr, const double *a, double *b, size_t j0)
{
    const size_t n = pr->n, *first = pr->first, *ptr = pr->ptr;
    double p1 = j0 >= 1 ? b[j0 - 1] : 0.0, p2 = j0 >= 2 ? b[j0 - 2] : 0.0;
    for (size_t j = j0; j < n; j++) {
        const double *col = a + ptr[j];
        size_t f = first[j], h = j - f;
        double s = 0.0;
        if (h >= 3) {
            const double *bb = b + f;
            for (size_t i = 0; i + 2 < h; i++) s += col[i] * bb[i];
        }
        if (h >= 2) s += col[h - 2] * p2;
        double w = b[j] - s;
        if (h >= 1) w -= col[h - 1] * p1;
        b[j] = w;
        p2 = p1;
        p1 = w;
    }
}

/* Backward: x = L^-T y in place, rows down to lo (rows below lo untouched:
 * the caller knows they stay zero). */
static void backward(const eeh_profile *pr, const double *a, double *b, size_t lo)
{
    const size_t n = pr->n, *first = pr->first, *ptr = pr->ptr;
    if (n == 0) return;
    /* c0: row j, complete; c1: row j - 1 with every update but column j's */
    double c0 = b[n - 1], c1 = n >= 2 ? b[n - 2] : 0.0;
    for (size_t j = n - 1;; j--) {
        const double *col = a + ptr[j];
        size_t f = first[j], h = j - f;
        double x = c0;
        b[j] = x;
        if (j == lo) break;
        c0 = h >= 1 ? c1 - col[h - 1] * x : c1;
        if (j >= 2) c1 = h >= 2 ? b[j - 2] - col[h - 2] * x : b[j - 2];
        if (h >= 3) {
            double *bb = b + f;
            for (size_t i = 0; i + 2 < h; i++) bb[i] -= col[i] * x;
        }
    }
}

void eeh_sky_solve(const eeh_profile *pr, const double *a, double *b)
{
    size_t n = pr->n;
    forward(pr, a, b, 0);
    for (size_t j = 0; j < n; j++) b[j] /= a[pr->ptr[j + 1] - 1];
    backward(pr, a, b, 0);
}

size_t eeh_sky_factor_inv(const eeh_profile *pr, double *a, double *dinv)
{
    size_t bad = eeh_sky_factor(pr, a);
    if (bad) return bad;
    for (size_t j = 0; j < pr->n; j++) dinv[j] = 1.0 / a[pr->ptr[j + 1] - 1];
    return 0;
}

void eeh_sky_solve_inv(const eeh_profile *pr, const double *a, const double *dinv, double *b)
{
    size_t n = pr->n;
    forward(pr, a, b, 0);
    for (size_t j = 0; j < n; j++) b[j] *= dinv[j];
    backward(pr, a, b, 0);
}

void eeh_sky_reach(const eeh_profile *pr, size_t *lo)
{
    /* mf[j] = min_{k >= j} first[k] (into lo), then lo[j] = j if nothing
     * at or after j reaches below j, else lo[mf[j]] (mf[j] < j, done) */
    size_t n = pr->n;
    for (size_t j = n; j-- > 0;) lo[j] = j + 1 < n && lo[j + 1] < pr->first[j] ? lo[j + 1] : pr->first[j];
    for (size_t j = 0; j < n; j++) lo[j] = lo[j] >= j ? j : lo[lo[j]];
}

void eeh_sky_unit_solve(const eeh_profile *pr, const double *a, const double *dinv, size_t d, size_t lo, double *c)
{
    size_t n = pr->n;
    memset(c, 0, n * sizeof *c);
    c[d] = 1.0;
    forward(pr, a, c, d);
    for (size_t j = d; j < n; j++) c[j] *= dinv[j];
    backward(pr, a, c, lo);
}

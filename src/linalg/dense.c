/* dense.c: see dense.h. */
#include "linalg/dense.h"

#include <math.h>
#include <stddef.h>

int eeh_small_solve(int n, double *J, double *b)
{
    for (int c = 0; c < n; c++) {
        int piv = c;
        for (int r = c + 1; r < n; r++)
            if (fabs(J[r * n + c]) > fabs(J[piv * n + c])) piv = r;
        if (J[piv * n + c] == 0.0) return -1;
        if (piv != c) {
            for (int k = 0; k < n; k++) {
                double t = J[c * n + k];
                J[c * n + k] = J[piv * n + k];
                J[piv * n + k] = t;
            }
            double t = b[c];
            b[c] = b[piv];
            b[piv] = t;
        }
        for (int r = c + 1; r < n; r++) {
            double f = J[r * n + c] / J[c * n + c];
            for (int k = c; k < n; k++) J[r * n + k] -= f * J[c * n + k];
            b[r] -= f * b[c];
        }
    }
    for (int r = n - 1; r >= 0; r--) {
        double s = b[r];
        for (int k = r + 1; k < n; k++) s -= J[r * n + k] * b[k];
        b[r] = s / J[r * n + r];
    }
    return 0;
}

int eeh_small_band_solve(int n, int p, int q, double *J, double *b)
{
    for (int c = 0; c < n; c++) {
        const double *jc = J + (size_t)c * n;
        double piv = jc[c];
        if (piv == 0.0) return -1;
        int rmax = c + p < n - 1 ? c + p : n - 1, kmax = c + q < n - 1 ? c + q : n - 1;
        for (int r = c + 1; r <= rmax; r++) {
            double *jr = J + (size_t)r * n;
            double f = jr[c] / piv;
            if (f == 0.0) continue;
            jr[c] = 0.0;
            for (int k = c + 1; k <= kmax; k++) jr[k] -= f * jc[k];
            b[r] -= f * b[c];
        }
    }
    for (int r = n - 1; r >= 0; r--) {
        const double *jr = J + (size_t)r * n;
        double s = b[r];
        int kmax = r + q < n - 1 ? r + q : n - 1;
        for (int k = r + 1; k <= kmax; k++) s -= jr[k] * b[k];
        b[r] = s / jr[r];
    }
    return 0;
}

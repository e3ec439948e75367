/* spectrum.c: radix-2 FFT and the Welch PSD estimator (see spectrum.h). */
#include <math.h>
#include <stdlib.h>

#include "model/spectrum.h"

int eeh_is_pow2(size_t n) { return n >= 1 && (n & (n - 1)) == 0; }

eeh_status eeh_fft(double *re, double *im, size_t n, int sign, eeh_error *err)
{
    if (!eeh_is_pow2(n)) return eeh_fail(err, EEH_E_INPUT, "FFT length %zu: allowed a power of two", n);
    /* bit reversal */
    for (size_t i = 1, j = 0; i < n; i++) {
        size_t bit = n >> 1;
        for (; j & bit; bit >>= 1) j ^= bit;
        j ^= bit;
        if (i < j) {
            double t = re[i]; re[i] = re[j]; re[j] = t;
            t = im[i]; im[i] = im[j]; im[j] = t;
        }
    }
    /* butterflies; the twiddle of each stage is computed directly (cos/sin
     * per k, not by recurrence) so the error stays at a few ulps for any n */
    const double pi = acos(-1.0);
    for (size_t len = 2; len <= n; len <<= 1) {
        size_t half = len >> 1;
        double ang = (sign < 0 ? -2.0 : 2.0) * pi / (double)len;
        for (size_t k = 0; k < half; k++) {
            double wr = cos(ang * (double)k), wi = sin(ang * (double)k);
            for (size_t i = k; i < n; i += len) {
                size_t j = i + half;
                double tr = re[j] * wr - im[j] * wi;
                double ti = re[j] * wi + im[j] * wr;
                re[j] = re[i] - tr;
                im[j] = im[i] - ti;
                re[i] += tr;
                im[i] += ti;
            }
        }
    }
    return EEH_OK;
}

eeh_status eeh_welch_psd(const double *x, size_t n, double dx, size_t seg, double *G, size_t *segments,
                         eeh_error *err)
{
    if (!eeh_is_pow2(seg) || seg < 2 || seg > n)
        return eeh_fail(err, EEH_E_INPUT, "Welch segment of %zu samples: allowed a power of two in [2, %zu]", seg, n);
    if (!(dx > 0.0) || !isfinite(dx))
        return eeh_fail(err, EEH_E_INPUT, "Welch sample spacing %g: allowed > 0", dx);
    double *w = malloc(seg * sizeof *w), *re = malloc(seg * sizeof *re), *im = malloc(seg * sizeof *im);
    if (!w || !re || !im) {
        free(w); free(re); free(im);
        return eeh_fail(err, EEH_E_NOMEM, "Welch PSD: out of memory (%zu samples)", seg);
    }
    const double pi = acos(-1.0);
    double w2 = 0.0;
    for (size_t j = 0; j < seg; j++) { /* periodic Hann: exact 50 % overlap-add */
        w[j] = 0.5 - 0.5 * cos(2.0 * pi * (double)j / (double)seg);
        w2 += w[j] * w[j];
    }
    size_t half = seg / 2, step = seg / 2, count = 0;
    for (size_t k = 0; k <= half; k++) G[k] = 0.0;
    eeh_status st = EEH_OK;
    for (size_t start = 0; start + seg <= n; start += step) {
        double mean = 0.0;
        for (size_t j = 0; j < seg; j++) mean += x[start + j];
        mean /= (double)seg;
        for (size_t j = 0; j < seg; j++) {
            re[j] = (x[start + j] - mean) * w[j];
            im[j] = 0.0;
        }
        if ((st = eeh_fft(re, im, seg, -1, err)) != EEH_OK) break;
        for (size_t k = 0; k <= half; k++) {
            double p = re[k] * re[k] + im[k] * im[k];
            G[k] += (k == 0 || k == half ? 1.0 : 2.0) * p;
        }
        count++;
    }
    /* |X_k|^2 dx / sum w^2 is the two-sided density; x2 folds it one-sided */
    double norm = dx / (w2 * (double)count);
    for (size_t k = 0; k <= half; k++) G[k] *= norm;
    if (segments) *segments = count;
    free(w); free(re); free(im);
    return st;
}

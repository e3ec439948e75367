/* spectrum.c: radix-2 FFT and the Welch PSD estimator (see spectrum.h). */
#include <math.h>
#include <stdlib.h>

#include "eeh/sim.h"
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

double eeh_spectrum_freq(int j)
{
    return EEH_SPECTRUM_F_MIN *
           pow(EEH_SPECTRUM_F_MAX / EEH_SPECTRUM_F_MIN, (double)j / (double)(EEH_SPECTRUM_POINTS - 1));
}

/* longest record periodogram'd in one piece with the 8x padding; longer
 * ones are cut into segments of EEH_CDF_SEG samples padded 2x, whose
 * periodograms add up (Bartlett, rectangular: with the record's mean
 * removed, their energies sum to the record's by Parseval), so memory
 * stays <= 2 x 2^22 doubles for any run length */
#define EEH_CDF_ONE ((size_t)1 << 19)
#define EEH_CDF_SEG ((size_t)1 << 21)

eeh_status eeh_spectrum_cdf(const double *x, size_t n, double dt, double cdf[], eeh_error *err)
{
    for (int j = 0; j < EEH_SPECTRUM_POINTS; j++) cdf[j] = NAN;
    if (n < 2) return eeh_fail(err, EEH_E_INPUT, "cumulative spectrum of %zu samples: allowed >= 2", n);
    if (!(dt > 0.0) || !isfinite(dt)) return eeh_fail(err, EEH_E_INPUT, "cumulative spectrum: sample spacing %g s: allowed > 0", dt);
    size_t seg = n <= EEH_CDF_ONE ? n : EEH_CDF_SEG, pad = n <= EEH_CDF_ONE ? 8 : 2;
    if (seg > n) seg = n;
    size_t m = 1;
    while (m < pad * seg) m <<= 1;
    size_t half = m / 2;
    double *re = malloc(m * sizeof *re), *im = malloc(m * sizeof *im), *P = calloc(half + 1, sizeof *P);
    if (!re || !im || !P) {
        free(re), free(im), free(P);
        return eeh_fail(err, EEH_E_NOMEM, "cumulative spectrum: out of memory (%zu points)", m);
    }
    double mean = 0.0;
    for (size_t i = 0; i < n; i++) mean += x[i];
    mean /= (double)n;
    eeh_status st = EEH_OK;
    for (size_t start = 0; start < n && st == EEH_OK; start += seg) {
        size_t len = n - start < seg ? n - start : seg;
        for (size_t i = 0; i < m; i++) re[i] = i < len ? x[start + i] - mean : 0.0, im[i] = 0.0;
        if ((st = eeh_fft(re, im, m, -1, err)) != EEH_OK) break;
        /* one-sided periodogram (doubled below m/2; DC holds what the
         * segment's own mean leaves, the record's being removed) */
        P[0] += re[0] * re[0];
        for (size_t k = 1; k <= half; k++) P[k] += (k == half ? 1.0 : 2.0) * (re[k] * re[k] + im[k] * im[k]);
    }
    if (st == EEH_OK) {
        /* cumulative in place: P[k] = sum over bins 0..k, bin k spanning
         * [(k - 1/2), (k + 1/2)] df (bin 0: [0, 1/2] df) */
        for (size_t k = 1; k <= half; k++) P[k] += P[k - 1];
        double sum = P[half], df = 1.0 / ((double)m * dt);
        for (int j = 0; j < EEH_SPECTRUM_POINTS && sum > 0; j++) {
            double u = eeh_spectrum_freq(j) / df - 0.5; /* bins wholly below: floor(u) */
            if (u >= (double)half) {
                cdf[j] = 1.0;
                continue;
            }
            if (u < 0) {
                cdf[j] = u > -0.5 ? P[0] * (2.0 * u + 1.0) / sum : 0.0; /* inside bin 0: [0, df/2] */
                continue;
            }
            size_t k = (size_t)u;
            cdf[j] = (P[k] + (u - (double)k) * (P[k + 1] - P[k])) / sum;
        }
    }
    free(re);
    free(im);
    free(P);
    return st;
}

static double cdf_at(const double cdf[], double f)
{
    if (!(f > 0)) return 0.0;
    if (f <= EEH_SPECTRUM_F_MIN) return cdf[0] * f / EEH_SPECTRUM_F_MIN;
    if (f >= EEH_SPECTRUM_F_MAX) return 1.0;
    double u = log(f / EEH_SPECTRUM_F_MIN) / log(EEH_SPECTRUM_F_MAX / EEH_SPECTRUM_F_MIN) * (EEH_SPECTRUM_POINTS - 1);
    int j = (int)u;
    if (j >= EEH_SPECTRUM_POINTS - 1) return cdf[EEH_SPECTRUM_POINTS - 1];
    return cdf[j] + (u - j) * (cdf[j + 1] - cdf[j]);
}

double eeh_band_share(const double cdf[], double f_lo, double f_hi)
{
    if (isnan(cdf[0]) || !(f_lo <= f_hi)) return NAN;
    return cdf_at(cdf, f_hi) - cdf_at(cdf, f_lo);
}

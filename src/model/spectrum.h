/* model/spectrum.h: the library's one FFT and one PSD estimator.
 *
 * No FFT dependency: an in-place iterative radix-2 FFT and a Welch
 * averaged-periodogram estimator on top of it. Internal to libeeh (and its
 * tests); used by the irregularity report and available to the metrics. */
#ifndef EEH_MODEL_SPECTRUM_H
#define EEH_MODEL_SPECTRUM_H

#include <stddef.h>
#include "eeh/status.h"

/* In-place complex DFT of length n (a power of two >= 1):
 * X_k = sum_j x_j exp(-2 pi i j k / n) (sign = -1) or the unscaled
 * inverse with exp(+...) (sign = +1). EEH_E_INPUT if n is not a power of 2. */
eeh_status eeh_fft(double *re, double *im, size_t n, int sign, eeh_error *err);

/* 1 if n is a power of two (n >= 1). */
int eeh_is_pow2(size_t n);

/* One-sided PSD estimate of x[0..n-1] sampled at spacing dx (unit u of the
 * abscissa, e.g. m): Welch's method with a Hann window, 50 % overlap and the
 * mean of each segment removed. seg (a power of two, <= n) is the segment
 * length in samples. G[0..seg/2] receives the PSD in x^2 per (1/u) at the
 * frequencies k / (seg dx), normalised so that sum_k G_k / (seg dx) is the
 * (windowed) variance; *segments receives the count averaged (may be NULL). */
eeh_status eeh_welch_psd(const double *x, size_t n, double dx, size_t seg, double *G, size_t *segments,
                         eeh_error *err);

/* The cumulative spectrum of x[0..n-1] (n >= 2, sampled at dt seconds):
 * cdf[j] = the share of its variance (mean removed) at frequencies up to
 * eeh_spectrum_freq(j), j = 0..EEH_SPECTRUM_POINTS-1 (eeh/sim.h). From the
 * periodogram of the whole record (rectangular window, so the shares of a
 * partition of [0, 1/(2 dt)] add up to 1 by Parseval), zero-padded to at
 * least 8 n points; the cumulative sum is interpolated linearly inside a
 * bin. A constant x (no variance) gives cdf = NAN. */
eeh_status eeh_spectrum_cdf(const double *x, size_t n, double dt, double cdf[], eeh_error *err);
/* Hz, the j-th frequency of the cumulative spectrum's grid: geometric from
 * EEH_SPECTRUM_F_MIN to EEH_SPECTRUM_F_MAX. */
double eeh_spectrum_freq(int j);
/* The share of the variance in [f_lo, f_hi] (Hz) from cdf (eeh_spectrum_cdf):
 * the cdf interpolated linearly in log f between grid points (linearly to 0
 * at f = 0 below the grid; 1 above it). NAN if cdf is, or f_lo > f_hi. */
double eeh_band_share(const double cdf[], double f_lo, double f_hi);

#endif

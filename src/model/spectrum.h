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

#endif

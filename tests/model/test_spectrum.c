/* test_spectrum.c: the library's radix-2 FFT and Welch PSD (model/spectrum.h). */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "eeh/irregularity.h"
#include "eeh/sim.h"
#include "model/spectrum.h"
#include "testutil.h"
#include "util/util.h"

START_TEST(fft_matches_direct_dft)
{
    /* Reference: the direct O(n^2) DFT sum; tolerance 1e-12 of the input
     * norm (rounding grows like log2 n). Forward then inverse returns n x. */
    const size_t n = 256;
    double re[256], im[256], x0[256], y0[256];
    eeh_rng r;
    eeh_rng_seed(&r, 7);
    for (size_t j = 0; j < n; j++) {
        re[j] = x0[j] = eeh_rng_uniform(&r) - 0.5;
        im[j] = y0[j] = eeh_rng_uniform(&r) - 0.5;
    }
    ck_assert_int_eq(eeh_fft(re, im, n, -1, NULL), EEH_OK);
    const double pi = acos(-1.0);
    for (size_t k = 0; k < n; k += 17) {
        double sr = 0.0, si = 0.0;
        for (size_t j = 0; j < n; j++) {
            double a = -2.0 * pi * (double)(j * k % n) / (double)n;
            sr += x0[j] * cos(a) - y0[j] * sin(a);
            si += x0[j] * sin(a) + y0[j] * cos(a);
        }
        ck_assert_double_eq_tol(re[k], sr, 1e-12 * n);
        ck_assert_double_eq_tol(im[k], si, 1e-12 * n);
    }
    ck_assert_int_eq(eeh_fft(re, im, n, +1, NULL), EEH_OK);
    for (size_t j = 0; j < n; j++) {
        ck_assert_double_eq_tol(re[j] / (double)n, x0[j], 1e-14);
        ck_assert_double_eq_tol(im[j] / (double)n, y0[j], 1e-14);
    }
    eeh_error err = {0};
    ck_assert_int_eq(eeh_fft(re, im, 100, -1, &err), EEH_E_INPUT);
    ck_assert_int_eq(eeh_fft(re, im, 1, -1, &err), EEH_OK);
}
END_TEST

START_TEST(welch_white_noise_level)
{
    /* Uniform white noise of variance 1/12 sampled at dx has the one-sided
     * PSD 2 (1/12) dx, flat up to 1/(2 dx). 2^18 samples, segments of 1024
     * (511 averaged): the mean over bins 8..504 matches within 1 % (scatter
     * of the mean ~ 0.2 %), and sum G df matches the variance within 1 %. */
    const size_t n = (size_t)1 << 18, seg = 1024;
    const double dx = 0.25;
    double *x = malloc(n * sizeof *x), G[513];
    ck_assert_ptr_nonnull(x);
    eeh_rng r;
    eeh_rng_seed(&r, 99);
    for (size_t j = 0; j < n; j++) x[j] = eeh_rng_uniform(&r) - 0.5;
    size_t segs = 0;
    ck_assert_int_eq(eeh_welch_psd(x, n, dx, seg, G, &segs, NULL), EEH_OK);
    ck_assert_uint_eq(segs, 2 * n / seg - 1);
    double level = 2.0 / 12.0 * dx, mean = 0.0, total = 0.0;
    for (size_t k = 8; k <= 504; k++) mean += G[k];
    mean /= 497.0;
    for (size_t k = 0; k <= seg / 2; k++) total += G[k] / (seg * dx);
    ck_assert_double_eq_tol(mean, level, 0.01 * level);
    ck_assert_double_eq_tol(total, 1.0 / 12.0, 0.01 / 12.0);
    eeh_error err = {0};
    ck_assert_int_eq(eeh_welch_psd(x, 100, dx, 128, G, NULL, &err), EEH_E_INPUT);
    ck_assert_int_eq(eeh_welch_psd(x, n, dx, 1000, G, NULL, &err), EEH_E_INPUT);
    free(x);
}
END_TEST

START_TEST(band_share_of_tones)
{
    /* Synthetic input of known spectrum: three sines of amplitudes 1, 0.5,
     * 2 at 5, 37 and 120 Hz (10 s at 1 kHz): each holds A^2 / sum A^2 of the
     * variance (1/5.25, 0.25/5.25, 4/5.25). A band around one tone, >= 7 Hz
     * clear of it, misses only the rectangular window's leakage beyond the
     * band edges, ~ 2 / (pi^2 T df) = 0.3 % of that tone: 1 % relative. */
    const double A[3] = {1.0, 0.5, 2.0}, f[3] = {5.0, 37.0, 120.0}, ph[3] = {0.3, 1.1, -0.4};
    const double lo[3] = {2.0, 30.0, 100.0}, hi[3] = {9.0, 45.0, 140.0};
    size_t n = 10000;
    double dt = 1e-3, *x = malloc(n * sizeof *x), cdf[EEH_SPECTRUM_POINTS];
    for (size_t i = 0; i < n; i++) {
        x[i] = 0.01; /* a mean, removed */
        for (int k = 0; k < 3; k++) x[i] += A[k] * sin(2 * EEHT_PI * f[k] * (double)i * dt + ph[k]);
    }
    eeh_error err = {0};
    ck_assert_msg(eeh_spectrum_cdf(x, n, dt, cdf, &err) == EEH_OK, "%s", err.msg);
    double total = 0, sum = 0;
    for (int k = 0; k < 3; k++) total += A[k] * A[k];
    for (int k = 0; k < 3; k++) {
        double share = eeh_band_share(cdf, lo[k], hi[k]), want = A[k] * A[k] / total;
        printf("tone %g Hz: band %g .. %g Hz share %.6f, expected %.6f (%+.3g %%)\n", f[k], lo[k], hi[k], share, want,
               100 * (share / want - 1));
        ck_assert_double_le(fabs(share / want - 1), 0.01);
        sum += share;
    }
    /* nothing between the bands but leakage: the three shares add up to 1 - 1 % */
    ck_assert_double_ge(sum, 0.99);
    /* a band clear of every tone holds only leakage: < 0.2 % */
    ck_assert_double_le(eeh_band_share(cdf, 60.0, 80.0), 0.002);
    /* the whole axis is the variance (Parseval; the last grid cell holds the
     * Nyquist bin partly, leakage 1e-6 of it) */
    printf("share 0 .. Nyquist + 1 Hz: 1 - %.3g\n", 1 - eeh_band_share(cdf, 0.0, 1.0 / (2 * dt) + 1.0));
    ck_assert_double_eq_tol(eeh_band_share(cdf, 0.0, 1.0 / (2 * dt) + 1.0), 1.0, 1e-6);
    /* a record longer than one periodogram (2^19 samples): cut into 2^21-sample
     * segments whose periodograms add up; 2.5e6 samples of the same tones
     * (2500 s at 1 kHz): the same shares, 1 % */
    size_t nl = 2500000;
    double *xl = malloc(nl * sizeof *xl);
    for (size_t i = 0; i < nl; i++) {
        xl[i] = 0.01;
        for (int k = 0; k < 3; k++) xl[i] += A[k] * sin(2 * EEHT_PI * f[k] * (double)i * dt + ph[k]);
    }
    ck_assert_msg(eeh_spectrum_cdf(xl, nl, dt, cdf, &err) == EEH_OK, "%s", err.msg);
    for (int k = 0; k < 3; k++) {
        double share = eeh_band_share(cdf, lo[k], hi[k]), want = A[k] * A[k] / total;
        printf("long record, tone %g Hz: share %.6f, expected %.6f\n", f[k], share, want);
        ck_assert_double_le(fabs(share / want - 1), 0.01);
    }
    free(xl);
    /* a constant has no spectrum */
    for (size_t i = 0; i < n; i++) x[i] = 2.0;
    ck_assert(eeh_spectrum_cdf(x, n, dt, cdf, &err) == EEH_OK);
    ck_assert(isnan(eeh_band_share(cdf, 1.0, 2.0)));
    free(x);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("spectrum");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, fft_matches_direct_dft);
    tcase_add_test(tc, welch_white_noise_level);
    tcase_add_test(tc, band_share_of_tones);
    suite_add_tcase(s, tc);
    return eeht_run_suite(s);
}

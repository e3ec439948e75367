/* test_spectrum.c: the library's radix-2 FFT and Welch PSD (model/spectrum.h). */
#include <check.h>
#include <math.h>
#include <stdlib.h>

#include "eeh/irregularity.h"
#include "model/spectrum.h"
#include "testutil.h"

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

int main(void)
{
    Suite *s = suite_create("spectrum");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, fft_matches_direct_dft);
    tcase_add_test(tc, welch_white_noise_level);
    suite_add_tcase(s, tc);
    return eeht_run_suite(s);
}

/* test_irregularity.c: track irregularity kinds, target spectra, the random
 * sample's variance and PSD, the CSV reader and the PRNG.
 *
 * References: the PSD formulas of shared/reference/track-parameters.md
 * ("Irregularity spectra"), evaluated independently in Python (values pinned
 * below); closed forms for harmonic/dip/bump; the published splitmix64 and
 * xoshiro256** reference code (Vigna, prng.di.unimi.it) for the PRNG. */
#define _GNU_SOURCE /* fopencookie, fmemopen */
#include <check.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "eeh/irregularity.h"
#include "eeh/sim.h"
#include "testutil.h"
#include "util/util.h"

static const int random_kinds[4] = {EEH_IRR_GERMAN_LOW, EEH_IRR_GERMAN_HIGH, EEH_IRR_CHINESE, EEH_IRR_FRA6};
static const char *const random_names[4] = {"german_low", "german_high", "chinese", "fra6"};

static double rel(double a, double b) { return fabs(a - b) / fabs(b); }

/* Composite Simpson in u = ln n of G(n) n du over [a, b]: an integral of
 * eeh_irreg_psd that shares nothing with eeh_irreg_psd_integral. */
static double quad_psd(int kind, double a, double b)
{
    const int m = 20000; /* even; the Chinese kinks cost O(h^2) locally: < 1e-7 relative */
    double ua = log(a), h = (log(b) - ua) / m, s = 0.0;
    for (int i = 0; i <= m; i++) {
        double n = exp(ua + i * h), f = eeh_irreg_psd(kind, n) * n;
        s += f * (i == 0 || i == m ? 1.0 : (i % 2 ? 4.0 : 2.0));
    }
    return s * h / 3.0;
}

static double variance(const double *r, size_t m)
{
    double mu = 0.0, v = 0.0;
    for (size_t j = 0; j < m; j++) mu += r[j];
    mu /= (double)m;
    for (size_t j = 0; j < m; j++) v += (r[j] - mu) * (r[j] - mu);
    return v / (double)m;
}

/* ---------------------------------------------------------------- (f) PRNG */

START_TEST(rng_known_outputs)
{
    /* splitmix64 from state 0: first output 0xe220a8397b1dcdaf (Vigna's
     * reference splitmix64.c); it is the first xoshiro state word. */
    eeh_rng r;
    eeh_rng_seed(&r, 0);
    ck_assert_uint_eq(r.s[0], 0xe220a8397b1dcdafULL);
    /* Seed 1: first three xoshiro256** outputs, computed once with an
     * independent Python transcription of the reference code and pinned. */
    eeh_rng_seed(&r, 1);
    ck_assert_uint_eq(eeh_rng_next(&r), 0xb3f2af6d0fc710c5ULL);
    ck_assert_uint_eq(eeh_rng_next(&r), 0x853b559647364ceaULL);
    ck_assert_uint_eq(eeh_rng_next(&r), 0x92f89756082a4514ULL);
}
END_TEST

START_TEST(rng_uniform_moments)
{
    /* 1e6 uniforms on [0, 1): mean 1/2 (sd 2.9e-4, tolerance 2e-3 ~ 7 sd),
     * variance 1/12 (sd 7.5e-5, tolerance 1e-3). */
    eeh_rng r;
    eeh_rng_seed(&r, 12345);
    const int n = 1000000;
    double s = 0.0, s2 = 0.0;
    for (int i = 0; i < n; i++) {
        double u = eeh_rng_uniform(&r);
        ck_assert(u >= 0.0 && u < 1.0);
        s += u;
        s2 += u * u;
    }
    double mean = s / n, var = s2 / n - mean * mean;
    ck_assert_double_eq_tol(mean, 0.5, 2e-3);
    ck_assert_double_eq_tol(var, 1.0 / 12.0, 1e-3);
}
END_TEST

/* ------------------------------------------------------------ the spectra */

START_TEST(psd_values_pinned)
{
    /* G(n) = 2 pi S(2 pi n) from the formulas of track-parameters.md,
     * evaluated in Python (double precision); tolerance 1e-12 relative. */
    static const double n[4] = {0.0125, 0.1, 0.5, 1.0};
    static const double ref[4][4] = {
        /* german_low, german_high, chinese, fra6 */
        {3.8080644582666077e-04, 1.0200172656071272e-03, 2.9700767504262825e-05, 8.554936677266219e-04},
        {4.0555854002476624e-06, 1.086317517923481e-05, 4.577349810277481e-07, 8.532977813531107e-06},
        {1.6543747553669255e-08, 4.431360951875694e-08, 4.320164372472164e-09, 3.476747880838573e-08},
        {1.0865417857979344e-09, 2.9103797833873243e-09, 3.9488e-10, 2.2833197178845765e-09},
    };
    for (int i = 0; i < 4; i++)
        for (int k = 0; k < 4; k++)
            ck_assert_msg(rel(eeh_irreg_psd(random_kinds[k], n[i]), ref[i][k]) < 1e-12, "%s at n = %g: %.17g vs %.17g",
                          random_names[k], n[i], eeh_irreg_psd(random_kinds[k], n[i]), ref[i][k]);
    ck_assert(isnan(eeh_irreg_psd(EEH_IRR_HARMONIC, 0.1)));
    ck_assert(isnan(eeh_irreg_psd(EEH_IRR_CSV, 0.1)));
    ck_assert(isnan(eeh_irreg_psd(EEH_IRR_GERMAN_LOW, 0.0)));
    ck_assert(isnan(eeh_irreg_psd(EEH_IRR_GERMAN_LOW, -1.0)));
    /* The Chinese fit is continuous to < 0.4 % at its breakpoints (the
     * published (A, k) pairs give jumps of -0.40 %, +0.06 %, -0.04 %): a
     * check of the transcription of the constants. Tolerance 0.5 %. */
    static const double br[3] = {0.0187, 0.0474, 0.1533};
    for (int i = 0; i < 3; i++) {
        double lo = eeh_irreg_psd(EEH_IRR_CHINESE, br[i] * (1 - 1e-12));
        double hi = eeh_irreg_psd(EEH_IRR_CHINESE, br[i]);
        ck_assert_msg(rel(lo, hi) < 5e-3, "breakpoint %g: %g vs %g", br[i], lo, hi);
    }
}
END_TEST

START_TEST(psd_integral_matches_quadrature)
{
    /* Closed-form integral vs Simpson quadrature of eeh_irreg_psd: 1e-6
     * relative, over the default band, a band across the Chinese breakpoints
     * and a narrow bin (the form used for the sample's amplitudes). */
    static const double band[3][2] = {{1.0 / 80.0, 1.0}, {0.01, 0.2}, {0.5, 0.502}};
    for (int k = 0; k < 4; k++)
        for (int b = 0; b < 3; b++) {
            double I = eeh_irreg_psd_integral(random_kinds[k], band[b][0], band[b][1]);
            double Q = quad_psd(random_kinds[k], band[b][0], band[b][1]);
            ck_assert_msg(rel(I, Q) < 1e-6, "%s [%g, %g]: %.10g vs %.10g", random_names[k], band[b][0], band[b][1], I, Q);
        }
    ck_assert(isnan(eeh_irreg_psd_integral(EEH_IRR_DIP, 0.1, 0.2)));
    ck_assert(isnan(eeh_irreg_psd_integral(EEH_IRR_CHINESE, 0.0, 0.2)));
    ck_assert_double_eq(eeh_irreg_psd_integral(EEH_IRR_FRA6, 0.2, 0.2), 0.0);
}
END_TEST

/* ----------------------------------------------------- (a) sample variance */

START_TEST(random_variance_matches_integral)
{
    /* (a) The variance of a 10 km sample, averaged over seeds 1..16, against
     * the Simpson integral of G over the default band 1-80 m. Per seed the
     * ratio scatters by 4 % (the long waves: 10 km holds only 125 of the
     * longest), so the 16-seed mean scatters by 1 %. Tolerance 4 %;
     * measured: +1.0 to +1.3 % (the kinds share the seeds' phases). */
    eeh_params p;
    eeh_params_default(&p);
    const double dx = 0.25, L = 10000.0;
    size_t m = (size_t)(L / dx);
    double *r = malloc(m * sizeof *r);
    ck_assert_ptr_nonnull(r);
    for (int k = 0; k < 4; k++) {
        p.irr_kind = random_kinds[k];
        double target = quad_psd(p.irr_kind, 1.0 / p.irr_lambda_max, 1.0 / p.irr_lambda_min), sum = 0.0;
        const int seeds = 16;
        for (int seed = 1; seed <= seeds; seed++) {
            p.irr_seed = seed;
            eeh_irreg *ir = NULL;
            eeh_error err = {0};
            ck_assert_msg(eeh_irreg_create(&p, 0.0, 70.0, &ir, &err) == EEH_OK, "%s", err.msg);
            eeh_irreg_sample(ir, 0.0, dx, m, r);
            sum += variance(r, m);
            eeh_irreg_destroy(ir);
        }
        double ratio = sum / seeds / target;
        ck_assert_msg(fabs(ratio - 1.0) < 0.04, "%s: variance / integral = %.4f", random_names[k], ratio);
    }
    /* scale multiplies r, so the variance by scale^2 (same seed: exact up to rounding) */
    p.irr_kind = EEH_IRR_GERMAN_LOW;
    p.irr_seed = 3;
    eeh_irreg *a = NULL, *b = NULL;
    ck_assert_int_eq(eeh_irreg_create(&p, 0.0, 70.0, &a, NULL), EEH_OK);
    p.irr_scale = 2.5;
    ck_assert_int_eq(eeh_irreg_create(&p, 0.0, 70.0, &b, NULL), EEH_OK);
    for (double s = 0.0; s < 70.0; s += 0.37)
        ck_assert_double_eq_tol(eeh_irreg_at(b, s), 2.5 * eeh_irreg_at(a, s), 1e-15);
    eeh_irreg_destroy(a);
    eeh_irreg_destroy(b);
    free(r);
}
END_TEST

/* ---------------------------------------------------------- (b) the PSD */

START_TEST(random_psd_matches_target)
{
    /* (b) Welch estimate of a 20 km sample (seed 1) against the target per
     * octave band inside 1-80 m: tolerance +-25 % (the figure);
     * measured within 1.5 % for every band and kind. Also the report's
     * variance figures: sample vs target within 5 % (measured +1.4 %). */
    eeh_params p;
    eeh_params_default(&p);
    for (int k = 0; k < 4; k++) {
        p.irr_kind = random_kinds[k];
        eeh_irreg_psd_table t;
        eeh_error err = {0};
        ck_assert_msg(eeh_irreg_sample_psd(&p, 20000.0, 1, &t, &err) == EEH_OK, "%s", err.msg);
        ck_assert_uint_eq(t.n_rows, 7); /* log2(80) = 6.3 octaves */
        ck_assert_double_eq_tol(t.rows[0].n_lo, 1.0 / 80.0, 1e-15);
        ck_assert_double_eq_tol(t.rows[t.n_rows - 1].n_hi, 1.0, 1e-15);
        ck_assert_uint_eq(t.n_samples, 80001);
        ck_assert_double_eq_tol(t.x[t.n_samples - 1], 20000.0, 1e-9);
        ck_assert(t.segments >= 10);
        for (size_t i = 0; i < t.n_rows; i++) {
            const eeh_irreg_psd_row *row = &t.rows[i];
            ck_assert(row->bins >= 16);
            ck_assert_msg(fabs(row->G_est / row->G_target - 1.0) < 0.25, "%s band %zu (%.3g-%.3g 1/m): est %g target %g",
                          random_names[k], i, row->n_lo, row->n_hi, row->G_est, row->G_target);
        }
        ck_assert_double_eq_tol(t.var_target, quad_psd(p.irr_kind, 1.0 / 80.0, 1.0), 1e-6 * t.var_target);
        ck_assert_msg(fabs(t.var_sample / t.var_target - 1.0) < 0.05, "%s: %g vs %g", random_names[k], t.var_sample,
                      t.var_target);
        eeh_irreg_psd_table_destroy(&t);
        ck_assert_ptr_null(t.rows);
    }
}
END_TEST

START_TEST(psd_report_of_a_harmonic)
{
    /* A deterministic input fixes the Welch normalisation: a harmonic of
     * amplitude A at 12 m puts A^2/2 into the band holding 1/12 1/m
     * (tolerance 1 %: the Hann main lobe is 4 bins inside a 42-bin band, 8 bins from its edge)
     * and nothing far from it; the target is NAN (not a random kind). */
    eeh_params p;
    eeh_params_default(&p);
    p.irr_kind = EEH_IRR_HARMONIC;
    p.irr_amplitude = 2e-3;
    p.irr_wavelength = 12.0;
    eeh_irreg_psd_table t;
    eeh_error err = {0};
    ck_assert_msg(eeh_irreg_sample_psd(&p, 8000.0, 0, &t, &err) == EEH_OK, "%s", err.msg);
    ck_assert_uint_eq(t.n_rows, 19); /* third octaves: ceil(3 log2 80) */
    ck_assert(isnan(t.var_target));
    double df = 1.0 / t.segment_length, A2 = 0.5 * p.irr_amplitude * p.irr_amplitude;
    ck_assert_double_eq_tol(t.var_sample, A2, 1e-3 * A2);
    int found = 0;
    for (size_t i = 0; i < t.n_rows; i++) {
        const eeh_irreg_psd_row *row = &t.rows[i];
        ck_assert(isnan(row->G_target));
        double power = row->G_est * (double)row->bins * df;
        if (row->n_lo < 1.0 / 12.0 && row->n_hi > 1.0 / 12.0) {
            found = 1;
            ck_assert_double_eq_tol(power, A2, 0.01 * A2);
        } else if (row->n_hi < 0.04 || row->n_lo > 0.17) {
            ck_assert_msg(power < 1e-6 * A2, "band %zu: %g", i, power);
        }
    }
    ck_assert(found);
    eeh_irreg_psd_table_destroy(&t);
    /* bad lengths are refused */
    ck_assert_int_eq(eeh_irreg_sample_psd(&p, 0.0, 0, &t, &err), EEH_E_INPUT);
    ck_assert_int_eq(eeh_irreg_sample_psd(&p, 1.0, 0, &t, &err), EEH_E_INPUT);
    ck_assert_int_eq(eeh_irreg_sample_psd(&p, 1000.0, 99, &t, &err), EEH_E_INPUT);
    eeh_irreg_psd_table_destroy(&t);
}
END_TEST

/* ------------------------------------------------- (c) common random numbers */

START_TEST(same_seed_same_sample)
{
    /* (c) The same seed gives the identical sample (bit for bit on the same
     * range; to interpolation accuracy 1e-6 rms on another range, since the
     * sample does not depend on the range); a different seed a different one
     * (max difference > the rms). */
    eeh_params p;
    eeh_params_default(&p);
    p.irr_kind = EEH_IRR_GERMAN_HIGH;
    p.irr_seed = 42;
    eeh_irreg *a = NULL, *b = NULL, *c = NULL, *d = NULL;
    ck_assert_int_eq(eeh_irreg_create(&p, -60.0, 10.0, &a, NULL), EEH_OK);
    ck_assert_int_eq(eeh_irreg_create(&p, -60.0, 10.0, &b, NULL), EEH_OK);
    ck_assert_int_eq(eeh_irreg_create(&p, -80.0, 30.0, &c, NULL), EEH_OK);
    p.irr_seed = 43;
    ck_assert_int_eq(eeh_irreg_create(&p, -60.0, 10.0, &d, NULL), EEH_OK);
    double ss = 0.0, maxdc = 0.0, maxdd = 0.0;
    int n = 0;
    for (double s = -60.0; s <= 10.0; s += 0.0137, n++) {
        double ra = eeh_irreg_at(a, s);
        ck_assert(ra == eeh_irreg_at(b, s));
        ss += ra * ra;
        maxdc = fmax(maxdc, fabs(ra - eeh_irreg_at(c, s)));
        maxdd = fmax(maxdd, fabs(ra - eeh_irreg_at(d, s)));
    }
    double rms = sqrt(ss / n);
    ck_assert_msg(maxdc < 1e-6 * rms, "other range: %g vs rms %g", maxdc, rms);
    ck_assert_msg(maxdd > rms, "other seed: max difference %g vs rms %g", maxdd, rms);
    eeh_irreg_destroy(a);
    eeh_irreg_destroy(b);
    eeh_irreg_destroy(c);
    eeh_irreg_destroy(d);
}
END_TEST

START_TEST(table_matches_cosine_sum)
{
    /* The O(1) table against the exact cosine sum, for every kind: error
     * < 1e-5 of the rms (bound h^4/384 max|r''''| with h = lambda_min/20;
     * measured <= 1.4e-6); the slope against the exact derivative's central
     * difference < 1e-3 of its rms. Outside the range: the exact sum. */
    eeh_params p;
    eeh_params_default(&p);
    const size_t m = 70001;
    double *ex = malloc(m * sizeof *ex);
    ck_assert_ptr_nonnull(ex);
    for (int k = 0; k < 4; k++) {
        p.irr_kind = random_kinds[k];
        eeh_irreg *ir = NULL;
        ck_assert_int_eq(eeh_irreg_create(&p, -60.0, 10.0, &ir, NULL), EEH_OK);
        eeh_irreg_sample(ir, -60.0, 1e-3, m, ex);
        double ss = 0.0, maxe = 0.0, sd = 0.0, maxsd = 0.0;
        for (size_t j = 0; j < m; j++) {
            ss += ex[j] * ex[j];
            maxe = fmax(maxe, fabs(eeh_irreg_at(ir, -60.0 + 1e-3 * (double)j) - ex[j]));
        }
        for (size_t j = 1; j + 1 < m; j++) {
            double fd = (ex[j + 1] - ex[j - 1]) / 2e-3;
            sd += fd * fd;
            maxsd = fmax(maxsd, fabs(eeh_irreg_slope(ir, -60.0 + 1e-3 * (double)j) - fd));
        }
        double rms = sqrt(ss / (double)m), srms = sqrt(sd / (double)(m - 2));
        ck_assert_msg(maxe < 1e-5 * rms, "%s: table error %g vs rms %g", random_names[k], maxe, rms);
        ck_assert_msg(maxsd < 1e-3 * srms, "%s: slope error %g vs rms %g", random_names[k], maxsd, srms);
        /* outside [-60, 10]: direct sum, same function */
        double out1;
        eeh_irreg_sample(ir, 25.0, 1.0, 1, &out1);
        ck_assert_double_eq_tol(eeh_irreg_at(ir, 25.0), out1, 1e-12 * rms);
        ck_assert(isnan(eeh_irreg_at(ir, NAN)));
        eeh_irreg_destroy(ir);
    }
    free(ex);
}
END_TEST

START_TEST(too_few_components_refused)
{
    /* Widest bin n_max (1 - 80^(-1/N)) must be < 1/range: 64 components over
     * 1-80 m give 1/dn = 15.1 m, refused for a 70 m track; the message names
     * the key and the smallest count (ceil(ln 80 / -ln(1 - 1/70)) = 305). */
    eeh_params p;
    eeh_params_default(&p);
    p.irr_kind = EEH_IRR_CHINESE;
    p.irr_components = 64;
    eeh_irreg *ir = NULL;
    eeh_error err = {0};
    ck_assert_int_eq(eeh_irreg_create(&p, -60.0, 10.0, &ir, &err), EEH_E_INPUT);
    ck_assert_ptr_null(ir);
    ck_assert_ptr_nonnull(strstr(err.msg, "irregularity.components"));
    ck_assert_ptr_nonnull(strstr(err.msg, ">= 305"));
    p.irr_components = 305;
    ck_assert_int_eq(eeh_irreg_create(&p, -60.0, 10.0, &ir, &err), EEH_OK);
    eeh_irreg_destroy(ir);
    ck_assert_int_eq(eeh_irreg_create(&p, 10.0, -60.0, &ir, &err), EEH_E_INPUT);
}
END_TEST

START_TEST(auto_components_follow_the_track)
{
    /* irregularity.components = auto (the default, stored 0): 1024 while
     * 1024 components cover the track (every run before auto had 1024, so
     * its sample is the same bit for bit), else 1024 x 2^k. Minimum N for
     * a track of length R at 1-80 m: ln 80 / -ln(1 - 1/R) (the widest bin
     * below 1/R), so 1024 cover R <= 1/(1 - 80^(-1/1024)) = 234.2 m, and the
     * 8-car train's 415.8 m of rail needs 1820 (message of h11train's run)
     * -> auto 2048. An explicit count is used exactly as given. */
    eeh_params p;
    eeh_params_default(&p);
    ck_assert_int_eq(p.irr_components, 0);
    eeh_error err = {0};
    size_t n = 0;
    ck_assert_int_eq(eeh_irreg_components(&p, 65.4, &n, &err), EEH_OK);
    ck_assert_uint_eq(n, 1024);
    double r_max = 1.0 / -expm1(-log(80.0) / 1024); /* 234.2 m */
    ck_assert_int_eq(eeh_irreg_components(&p, r_max * (1 - 1e-9), &n, &err), EEH_OK);
    ck_assert_uint_eq(n, 1024);
    ck_assert_int_eq(eeh_irreg_components(&p, r_max * (1 + 1e-6), &n, &err), EEH_OK);
    ck_assert_uint_eq(n, 2048);
    ck_assert_int_eq(eeh_irreg_components(&p, 415.8, &n, &err), EEH_OK);
    ck_assert_uint_eq(n, 2048);
    /* the same sample as an explicit 1024 on the default one-car rail: bit for bit */
    eeh_irreg *a = NULL, *b = NULL;
    ck_assert_int_eq(eeh_irreg_create(&p, -35.7, 29.7, &a, &err), EEH_OK);
    ck_assert_uint_eq(eeh_irreg_count(a), 1024);
    SET(&p, "irregularity.components", "1024");
    ck_assert_int_eq(eeh_irreg_create(&p, -35.7, 29.7, &b, &err), EEH_OK);
    for (int i = 0; i <= 1000; i++) {
        double s = -35.7 + 65.4 * i / 1000.0;
        ck_assert(eeh_irreg_at(a, s) == eeh_irreg_at(b, s) && eeh_irreg_slope(a, s) == eeh_irreg_slope(b, s));
    }
    eeh_irreg_destroy(a);
    eeh_irreg_destroy(b);
    /* explicit: kept exactly, refused below the minimum (naming it) */
    ck_assert_int_eq(eeh_irreg_components(&p, 415.8, &n, &err), EEH_E_INPUT);
    ck_assert_msg(strstr(err.msg, "'irregularity.components' = 1024: allowed >= 1820") != NULL, "%s", err.msg);
    SET(&p, "irregularity.components", "1900");
    ck_assert_int_eq(eeh_irreg_components(&p, 415.8, &n, &err), EEH_OK);
    ck_assert_uint_eq(n, 1900);
    /* the key's word: "auto" and 0 both mean auto, 1..7 stay refused */
    char buf[32];
    eeh_params_format(&p, eeh_param_find("irregularity.components"), buf, sizeof buf);
    ck_assert_str_eq(buf, "1900");
    SET(&p, "irregularity.components", "auto");
    ck_assert_int_eq(p.irr_components, 0);
    eeh_params_format(&p, eeh_param_find("irregularity.components"), buf, sizeof buf);
    ck_assert_str_eq(buf, "auto");
    ck_assert_int_eq(eeh_params_set(&p, "irregularity.components", "7", &err), EEH_E_INPUT);
    ck_assert_msg(strstr(err.msg, "allowed auto or an integer in [8, 1000000]") != NULL, "%s", err.msg);
    ck_assert_int_eq(eeh_params_set_number(&p, "irregularity.components", 0, &err), EEH_OK);
    ck_assert_int_eq(p.irr_components, 0);
}
END_TEST

START_TEST(long_train_components_checked_in_the_plan)
{
    /* An 8-car train (415.8 m of rail): the default auto runs (2048), an
     * explicit 1024 is refused by the run plan itself, before anything is
     * built or a long run is announced (eeh simulate prints its notice after
     * the plan). */
    eeh_params p;
    eeh_params_default(&p);
    eeh_run_plan pl;
    eeh_error err = {0};
    ck_assert_msg(eeh_run_plan_get(&p, &pl, &err) == EEH_OK, "%s", err.msg);
    ck_assert_int_eq(pl.irr_components, 1024); /* one car: 65.4 m */
    ck_assert_double_eq_tol(pl.irr_s1 - pl.irr_s0, 65.4, 1e-9);
    SET(&p, "vehicle.cars", "8");
    ck_assert_msg(eeh_run_plan_get(&p, &pl, &err) == EEH_OK, "%s", err.msg);
    ck_assert_int_eq(pl.irr_components, 2048);
    ck_assert_double_eq_tol(pl.irr_s1 - pl.irr_s0, 415.8, 1e-9);
    SET(&p, "irregularity.components", "1024");
    ck_assert_int_eq(eeh_run_plan_get(&p, &pl, &err), EEH_E_INPUT);
    ck_assert_msg(strstr(err.msg, "allowed >= 1820 for a track of 415.8 m") != NULL, "%s", err.msg);
    SET(&p, "irregularity.kind", "none"); /* no sample: no count needed */
    ck_assert_msg(eeh_run_plan_get(&p, &pl, &err) == EEH_OK, "%s", err.msg);
}
END_TEST

/* ------------------------------------------------ (d) deterministic kinds */

START_TEST(harmonic_dip_bump_closed_form)
{
    /* (d) Closed forms (include/eeh/irregularity.h), tolerance 1e-15 m. */
    eeh_params p;
    eeh_params_default(&p);
    eeh_irreg *ir = NULL;
    const double pi = acos(-1.0), A = 3e-3, L = 2.0, s0 = -1.5;

    p.irr_kind = EEH_IRR_NONE;
    ck_assert_int_eq(eeh_irreg_create(&p, -10.0, 10.0, &ir, NULL), EEH_OK);
    ck_assert_double_eq(eeh_irreg_at(ir, 1.234), 0.0);
    ck_assert_double_eq(eeh_irreg_slope(ir, 1.234), 0.0);
    eeh_irreg_destroy(ir);

    p.irr_kind = EEH_IRR_HARMONIC;
    p.irr_amplitude = A;
    p.irr_wavelength = L;
    p.irr_scale = 7.0; /* not applied to harmonic/dip/bump */
    ck_assert_int_eq(eeh_irreg_create(&p, -10.0, 10.0, &ir, NULL), EEH_OK);
    ck_assert_int_eq(eeh_irreg_kind(ir), EEH_IRR_HARMONIC);
    for (double s = -3.0; s <= 3.0; s += 0.173) {
        ck_assert_double_eq_tol(eeh_irreg_at(ir, s), A * cos(2 * pi * s / L), 1e-15);
        ck_assert_double_eq_tol(eeh_irreg_slope(ir, s), -A * 2 * pi / L * sin(2 * pi * s / L), 1e-14);
    }
    ck_assert_double_eq_tol(eeh_irreg_at(ir, 0.0), A, 1e-18);
    ck_assert_double_eq_tol(eeh_irreg_at(ir, L / 2), -A, 1e-18);
    eeh_irreg_destroy(ir);

    p.irr_position = s0;
    for (int bump = 0; bump < 2; bump++) {
        p.irr_kind = bump ? EEH_IRR_BUMP : EEH_IRR_DIP;
        double sign = bump ? -1.0 : 1.0;
        ck_assert_int_eq(eeh_irreg_create(&p, -10.0, 10.0, &ir, NULL), EEH_OK);
        ck_assert_double_eq_tol(eeh_irreg_at(ir, s0), sign * A, 1e-18);          /* depth at the centre */
        ck_assert_double_eq_tol(eeh_irreg_at(ir, s0 + L / 4), sign * A / 2, 1e-18); /* half depth at L/4 */
        ck_assert_double_eq_tol(eeh_irreg_at(ir, s0 - L / 2), 0.0, 1e-18);
        ck_assert_double_eq_tol(eeh_irreg_at(ir, s0 + L / 2), 0.0, 1e-18);
        ck_assert_double_eq(eeh_irreg_at(ir, s0 + L / 2 + 1e-9), 0.0);
        ck_assert_double_eq(eeh_irreg_at(ir, s0 - 5.0), 0.0);
        ck_assert_double_eq(eeh_irreg_slope(ir, s0 + 3.0), 0.0);
        for (double s = s0 - L / 2; s <= s0 + L / 2; s += 0.0917) {
            double u = s - s0 + L / 2;
            ck_assert_double_eq_tol(eeh_irreg_at(ir, s), sign * A / 2 * (1 - cos(2 * pi * u / L)), 1e-15);
            ck_assert_double_eq_tol(eeh_irreg_slope(ir, s), sign * A / 2 * (2 * pi / L) * sin(2 * pi * u / L), 1e-14);
        }
        eeh_irreg_destroy(ir);
    }
}
END_TEST

/* ------------------------------------------------------------ (e) csv */

static void write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    ck_assert_ptr_nonnull(f);
    fputs(text, f);
    fclose(f);
}

/* name in the test's directory, as a path relative to it (the test works
 * there): irr_file holds fewer than EEH_PATH_LEN characters, which a deep
 * clone's EEH_TEST_TMP alone may exceed. */
static void tmp_path(char *buf, size_t n, const char *name)
{
    mkdir(EEH_TEST_TMP, 0777);
    ck_assert_int_eq(chdir(EEH_TEST_TMP), 0);
    ck_assert((size_t)snprintf(buf, n, "%s", name) < n);
}

START_TEST(csv_profile)
{
    /* (e) Linear interpolation (exact for the values below, 1e-15 m),
     * 0 outside, scale applied; comments, blank lines, CRLF and one header
     * line accepted. */
    eeh_params p;
    eeh_params_default(&p);
    p.irr_kind = EEH_IRR_CSV;
    p.irr_scale = 2.0;
    tmp_path(p.irr_file, sizeof p.irr_file, "ok.csv");
    write_file(p.irr_file, "# measured profile\n"
                           "x (m), r (m)\r\n"
                           "\n"
                           "-1.0, 0.0   # start\n"
                           "0.0,1e-3\n"
                           "  2.0 ,-1e-3\r\n");
    eeh_irreg *ir = NULL;
    eeh_error err = {0};
    ck_assert_msg(eeh_irreg_create(&p, -5.0, 5.0, &ir, &err) == EEH_OK, "%s", err.msg);
    ck_assert_double_eq_tol(eeh_irreg_at(ir, -0.5), 2.0 * 0.5e-3, 1e-15);
    ck_assert_double_eq_tol(eeh_irreg_at(ir, 0.0), 2.0 * 1e-3, 1e-15);
    ck_assert_double_eq_tol(eeh_irreg_at(ir, 1.0), 0.0, 1e-15);
    ck_assert_double_eq_tol(eeh_irreg_at(ir, 1.5), 2.0 * -0.5e-3, 1e-15);
    ck_assert_double_eq_tol(eeh_irreg_at(ir, 2.0), 2.0 * -1e-3, 1e-15);
    ck_assert_double_eq_tol(eeh_irreg_slope(ir, 1.0), 2.0 * -1e-3, 1e-15);
    ck_assert_double_eq(eeh_irreg_at(ir, -1.0001), 0.0);
    ck_assert_double_eq(eeh_irreg_at(ir, 2.0001), 0.0);
    ck_assert_double_eq(eeh_irreg_at(ir, 100.0), 0.0);
    eeh_irreg_destroy(ir);
}
END_TEST

START_TEST(csv_errors_name_file_line)
{
    /* (e) Malformed files: one-line messages naming file:line and the key. */
    static const struct {
        const char *text, *line, *what;
    } cases[] = {
        {"x,r\n0,0\n1,abc\n", ":3:", "expected a row 'x,r'"},
        {"# c\n0,0\n1,2,3\n", ":3:", "expected a row 'x,r'"},
        {"0,0\n1,1\nx,r\n", ":3:", "expected a row 'x,r'"}, /* a header only first */
        {"0,0\n1,0\n1,1\n", ":3:", "does not increase"},
        {"0,0\n1,nan\n", ":2:", "finite"},
        {"0 0\n", ":1:", "expected a row 'x,r'"},
        {"# only\n0,1\n", ":2:", "at least 2 rows"},
    };
    eeh_params p;
    eeh_params_default(&p);
    p.irr_kind = EEH_IRR_CSV;
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char name[32];
        snprintf(name, sizeof name, "bad%zu.csv", i);
        tmp_path(p.irr_file, sizeof p.irr_file, name);
        write_file(p.irr_file, cases[i].text);
        eeh_irreg *ir = NULL;
        eeh_error err = {0};
        ck_assert_int_eq(eeh_irreg_create(&p, -5.0, 5.0, &ir, &err), EEH_E_INPUT);
        ck_assert_ptr_null(ir);
        char where[300];
        snprintf(where, sizeof where, "%s%s", p.irr_file, cases[i].line);
        ck_assert_msg(strstr(err.msg, where) != NULL, "case %zu: '%s' lacks '%s'", i, err.msg, where);
        ck_assert_msg(strstr(err.msg, cases[i].what) != NULL, "case %zu: '%s'", i, err.msg);
        ck_assert_ptr_nonnull(strstr(err.msg, "irregularity.file"));
        ck_assert_ptr_null(strchr(err.msg, '\n'));
    }
    tmp_path(p.irr_file, sizeof p.irr_file, "missing.csv");
    remove(p.irr_file);
    eeh_irreg *ir = NULL;
    eeh_error err = {0};
    ck_assert_int_eq(eeh_irreg_create(&p, -5.0, 5.0, &ir, &err), EEH_E_IO);
    ck_assert_ptr_nonnull(strstr(err.msg, "missing.csv"));
    p.irr_file[0] = '\0';
    ck_assert_int_eq(eeh_irreg_create(&p, -5.0, 5.0, &ir, &err), EEH_E_INPUT);
}
END_TEST

/* An endless stream (fopencookie): rows "k,0" (k = 0, 1, ...) or lines of
 * 1000 '#' (a comment), to reach the reader's limits without a file. */
typedef struct endless {
    int rows;
    unsigned long k;
    char buf[1100];
    size_t len, pos;
} endless;

static ssize_t endless_read(void *c, char *out, size_t n)
{
    endless *e = c;
    size_t done = 0;
    while (done < n) {
        if (e->pos == e->len) {
            if (e->rows) e->len = (size_t)snprintf(e->buf, sizeof e->buf, "%lu,0\n", e->k++);
            else memset(e->buf, '#', 1000), e->buf[1000] = '\n', e->len = 1001;
            e->pos = 0;
        }
        size_t m = e->len - e->pos < n - done ? e->len - e->pos : n - done;
        memcpy(out + done, e->buf + e->pos, m);
        e->pos += m, done += m;
    }
    return (ssize_t)done;
}

/* Issue 7 item 8: the reader had no size limit (file = /dev/zero grew past
 * 1.2 GB) and a NUL in a row dropped the row. Now: stated limits
 * (EEH_IRREG_CSV_MAX_ROWS/BYTES/LINE) and errors naming file:line. */
START_TEST(csv_limits_and_nul)
{
    cookie_io_functions_t io = {.read = endless_read};
    double *x = NULL, *r = NULL;
    size_t n = 0;
    eeh_error err = {0};
    endless rows = {.rows = 1};
    FILE *f = fopencookie(&rows, "r", io);
    ck_assert_int_eq(eeh_irreg_csv_read(f, "rows.csv", 1.0, &x, &r, &n, &err), EEH_E_INPUT);
    fclose(f);
    ck_assert_msg(strstr(err.msg, "rows.csv:5000001: key 'irregularity.file': more than 5000000 rows"), "%s", err.msg);
    ck_assert_ptr_null(x);
    ck_assert_uint_eq(n, 0);
    endless bytes = {.rows = 0};
    f = fopencookie(&bytes, "r", io);
    ck_assert_int_eq(eeh_irreg_csv_read(f, "big.csv", 1.0, &x, &r, &n, &err), EEH_E_INPUT);
    fclose(f);
    /* 256 MiB of 1001-byte lines: the limit falls in line 268168 (268167 x 1001 < 2^28) */
    ck_assert_msg(strstr(err.msg, "big.csv:268168: key 'irregularity.file': larger than 268435456 bytes"), "%s",
                  err.msg);
    /* a NUL byte (here the whole of /dev/zero) */
    f = fopen("/dev/zero", "rb");
    ck_assert_ptr_nonnull(f);
    ck_assert_int_eq(eeh_irreg_csv_read(f, "/dev/zero", 1.0, &x, &r, &n, &err), EEH_E_INPUT);
    fclose(f);
    ck_assert_msg(strstr(err.msg, "/dev/zero:1: key 'irregularity.file': line contains a NUL byte"), "%s", err.msg);
    static const char nul_row[] = "x,r\n0,0\n1,\0 0.5\n2,0\n";
    f = fmemopen((void *)nul_row, sizeof nul_row - 1, "r");
    ck_assert_int_eq(eeh_irreg_csv_read(f, "n.csv", 1.0, &x, &r, &n, &err), EEH_E_INPUT);
    fclose(f);
    ck_assert_msg(strstr(err.msg, "n.csv:3: ") && strstr(err.msg, "NUL"), "%s", err.msg);
    /* a long line */
    char longline[1200];
    memset(longline, '1', sizeof longline);
    memcpy(longline, "0,0\n1,", 6);
    longline[sizeof longline - 1] = '\n';
    f = fmemopen(longline, sizeof longline, "r");
    ck_assert_int_eq(eeh_irreg_csv_read(f, "l.csv", 1.0, &x, &r, &n, &err), EEH_E_INPUT);
    fclose(f);
    ck_assert_msg(strstr(err.msg, "l.csv:2: key 'irregularity.file': line longer than 1024 characters"), "%s", err.msg);
    /* CR-only line ends are line ends (the old reader saw one line) */
    static const char cr[] = "x,r\r0,0\r1,0.5\r\r2,0\r";
    f = fmemopen((void *)cr, sizeof cr - 1, "r");
    ck_assert_msg(eeh_irreg_csv_read(f, "cr.csv", 2.0, &x, &r, &n, &err) == EEH_OK, "%s", err.msg);
    fclose(f);
    ck_assert_uint_eq(n, 3);
    ck_assert_double_eq(x[2], 2.0);
    ck_assert_double_eq(r[1], 1.0);
    free(x);
    free(r);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("irregularity");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, rng_known_outputs);
    tcase_add_test(tc, rng_uniform_moments);
    tcase_add_test(tc, psd_values_pinned);
    tcase_add_test(tc, psd_integral_matches_quadrature);
    tcase_add_test(tc, random_variance_matches_integral);
    tcase_add_test(tc, random_psd_matches_target);
    tcase_add_test(tc, psd_report_of_a_harmonic);
    tcase_add_test(tc, same_seed_same_sample);
    tcase_add_test(tc, table_matches_cosine_sum);
    tcase_add_test(tc, too_few_components_refused);
    tcase_add_test(tc, auto_components_follow_the_track);
    tcase_add_test(tc, long_train_components_checked_in_the_plan);
    tcase_add_test(tc, harmonic_dip_bump_closed_form);
    tcase_add_test(tc, csv_profile);
    tcase_add_test(tc, csv_errors_name_file_line);
    tcase_add_test(tc, csv_limits_and_nul);
    suite_add_tcase(s, tc);
    return eeht_run_suite(s);
}

/* eeh/irregularity.h: vertical track irregularity r(s).
 *
 * s is the track coordinate in metres measured from the observation point
 * (s = x - x_obs); r is positive when the rail surface is LOWER (a dip), so
 * the wheel follows it downward. Kinds: none, harmonic, dip, bump, random
 * samples of published PSDs (German high-speed low/high interference, Chinese
 * high-speed ballastless TB/T 3352-2014, US FRA class 6), or a CSV profile.
 *
 * Kinds (keys irregularity.*):
 *   harmonic  r = A cos(2 pi s / lambda)                      (A = amplitude, lambda = wavelength)
 *   dip       r = (A/2)(1 - cos(2 pi (s - s0 + L/2) / L)) for |s - s0| <= L/2, else 0
 *   bump      the same with r negative                        (s0 = position, L = wavelength)
 *   random    r = scale * sum_k a_k cos(2 pi n_k s + phi_k), see eeh_irreg_create
 *   csv       r = scale * linear interpolation of the file's (x, r) rows, 0 outside
 * Harmonic, dip and bump are not scaled by irregularity.scale. */
#ifndef EEH_IRREGULARITY_H
#define EEH_IRREGULARITY_H

#include <stddef.h>
#include <stdio.h>
#include "eeh/params.h"
#include "eeh/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct eeh_irreg eeh_irreg;

/* Build the irregularity of the parameters for s in [s_min, s_max] (m).
 * Random kinds draw their sample once here from irregularity.seed.
 *
 * Random sample: the band [n_min, n_max] = [1/lambda_max, 1/lambda_min]
 * (cycles/m) is cut into N = irregularity.components bins of equal width in
 * log n. Component k has its frequency n_k uniform (in n) inside its bin and
 * a uniform phase; its amplitude is a_k = sqrt(2 * integral of G over the
 * bin), i.e. sqrt(2 G(n_k) dn_k) with the bin integral taken exactly, so the
 * sample variance converges to the integral of G over the band for every
 * seed, and the expected periodogram is G (the jitter makes the band
 * integral of a_k^2/2 unbiased; without it, log-spaced lines sit on a fixed
 * grid). Log spacing puts as many components in every octave (162 per
 * octave at the defaults), where a uniform grid with dn = 1/(s_max - s_min)
 * (0.015 1/m on the default 65 m rail) would put at most one component in
 * the 40-80 m octave that carries most of the variance, so each sample's
 * variance would scatter by tens of % and the long-wave PSD would not be
 * represented; it would also repeat exactly after 1/dn. The widest
 * bin (at n_max) must still satisfy 1/dn >= s_max - s_min, so the sample
 * does not look periodic over the simulated track; otherwise this fails
 * naming irregularity.components and the smallest allowed count.
 * The sample depends on seed, kind, band, components and scale only, not on
 * [s_min, s_max]: the same seed gives the same r(s) on any range.
 *
 * Speed: a random sample is tabulated here on a uniform grid of spacing
 * h <= lambda_min / 20 over [s_min, s_max] with exact slopes, and
 * eeh_irreg_at interpolates (cubic Hermite, O(1)); the interpolation error
 * is below h^4/384 max|r''''|, i.e. < 3e-5 of the amplitude of a component
 * at lambda_min and far less for the sample (tests/model: < 1e-5 of the rms, measured 1.4e-6).
 * Outside [s_min, s_max] the cosine sum is evaluated directly (exact, O(N)). */
eeh_status eeh_irreg_create(const eeh_params *p, double s_min, double s_max, eeh_irreg **out, eeh_error *err);
void eeh_irreg_destroy(eeh_irreg *ir);

/* Component count of a random sample for a track of length range (m):
 * irregularity.components as given (EEH_E_INPUT naming the key and the
 * minimum if the track needs more), or for auto (0) EEH_IRREG_AUTO_COMPONENTS
 * (every sample before auto had this count, so their runs are unchanged),
 * doubled while the track needs more: a one-car run keeps 1024, an 8-car
 * run's 416 m of track (at least 1820) gets 2048. An auto sample therefore
 * depends on the track's length when it is longer than 1024 components
 * cover (about 230 m at the default band 1-80 m). */
#define EEH_IRREG_AUTO_COMPONENTS 1024
#define EEH_IRREG_MAX_COMPONENTS 1000000 /* the registry's maximum */
eeh_status eeh_irreg_components(const eeh_params *p, double range, size_t *count, eeh_error *err);
/* The input checks eeh_irreg_create makes for [s_min, s_max] (range,
 * components, table size of a random sample), without drawing the sample
 * or reading a csv file: for the run plan, so a bad count is reported
 * before a run starts. */
eeh_status eeh_irreg_check(const eeh_params *p, double s_min, double s_max, eeh_error *err);
/* Components of a random sample (0 for the other kinds). */
size_t eeh_irreg_count(const eeh_irreg *ir);

/* Limits of a CSV profile (kind csv; docs/problem-format.md): bytes in the
 * file, data rows, characters in a line. Larger input is refused with
 * FILE:LINE, never cut. 5e6 rows are 1250 km at 0.25 m spacing. */
#define EEH_IRREG_CSV_MAX_BYTES (256ul << 20)
#define EEH_IRREG_CSV_MAX_ROWS 5000000
#define EEH_IRREG_CSV_MAX_LINE 1024
/* Read a CSV profile from f (path names it in messages): an optional header
 * line, then rows "x,r" (m, m; x strictly increasing), '#' comments, blank
 * lines; LF, CRLF or CR line ends. r is multiplied by scale. On success
 * *x and *r are malloc'ed arrays of *n >= 2 values (the caller frees them).
 * Errors name "FILE:LINE: key 'irregularity.file'": a malformed, non-finite
 * or unsorted row, a NUL byte, a limit above, fewer than 2 rows. */
eeh_status eeh_irreg_csv_read(FILE *f, const char *path, double scale, double **x, double **r, size_t *n,
                              eeh_error *err);
/* r(s) in m. */
double eeh_irreg_at(const eeh_irreg *ir, double s);
/* dr/ds (1), consistent with eeh_irreg_at (for the contact velocity v dr/ds). */
double eeh_irreg_slope(const eeh_irreg *ir, double s);
/* r at s0 + j h, j = 0..m-1 (s0, h in m): the exact cosine sum for random
 * kinds (no table; any range), eeh_irreg_at otherwise. For long samples. */
void eeh_irreg_sample(const eeh_irreg *ir, double s0, double h, size_t m, double *r);
/* The kind (eeh_irr_kind) the irregularity was built for. */
int eeh_irreg_kind(const eeh_irreg *ir);

/* One-sided target PSD of a random kind, G(n) in m^2/(cycle/m) at spatial
 * frequency n in cycles/m (G(n) = 2 pi S(Omega = 2 pi n)). NAN for
 * non-random kinds and for n <= 0. Formulas exactly as in
 * shared/reference/track-parameters.md, "Irregularity spectra":
 *   german_low/high: S(Om) = A_v Om_c^2 / ((Om^2 + Om_r^2)(Om^2 + Om_c^2)) m^2/(rad/m),
 *                    Om_c = 0.8246, Om_r = 0.0206 rad/m, A_v = 4.032e-7 / 1.080e-6 m rad;
 *   chinese:         G(n) = 1e-6 A / n^k (S(n) in mm^2/(1/m)), breakpoints 0.0187, 0.0474, 0.1533 1/m;
 *   fra6:            S(Om) = 0.25 A_v Om_c^2 / (Om^2 (Om^2 + Om_c^2)),
 *                    A_v = 0.0339 cm^2 rad/m = 3.39e-6 m^2 rad/m, Om_c = 0.8245 rad/m. */
double eeh_irreg_psd(int kind, double n);
/* Integral of G(n) over [n_lo, n_hi] (cycles/m), in m^2: the variance of a
 * sample limited to that band. Closed form. NAN for non-random kinds or
 * 0 < n_lo <= n_hi not holding. */
double eeh_irreg_psd_integral(int kind, double n_lo, double n_hi);
/* 1 if kind is one of the random PSD kinds. */
int eeh_irreg_kind_is_random(int kind);

/* --- `eeh irregularity`: a long sample and its estimated PSD ------------- */

/* One frequency band of the PSD comparison. */
typedef struct eeh_irreg_psd_row {
    double n;          /* cycles/m, band centre (geometric mean of the edges) */
    double n_lo, n_hi; /* cycles/m, band edges */
    double wavelength; /* m, 1 / n */
    double G_est;      /* m^2/(cycle/m), Welch estimate averaged over the band's bins */
    double G_target;   /* m^2/(cycle/m), scale^2 G averaged over the band (NAN: not random) */
    size_t bins;       /* 1, periodogram bins averaged into G_est */
} eeh_irreg_psd_row;

typedef struct eeh_irreg_psd_table {
    size_t n_rows;
    eeh_irreg_psd_row *rows;  /* bands from n_min = 1/lambda_max up to n_max = 1/lambda_min */
    size_t n_samples;
    double *x;                /* m, sample positions 0, dx, 2 dx, ... */
    double *r;                /* m, r(x) */
    double dx;                /* m, sample spacing (lambda_min / 4) */
    double var_sample;        /* m^2, variance of r over the sample */
    double var_target;        /* m^2, scale^2 integral of G over the band (NAN: not random) */
    double segment_length;    /* m, Welch segment (Hann window, 50 % overlap) */
    size_t segments;          /* 1, segments averaged */
} eeh_irreg_psd_table;

/* Draw the irregularity of p over x in [0, length_m] (m), estimate its
 * one-sided PSD (Welch: Hann window, 50 % overlap, segments of about
 * 16 lambda_max rounded to a power of two of samples, fewer if the sample
 * is short) and average estimate and target over bands of 1/bands_per_octave
 * octave (0 = 3, third octaves) between 1/lambda_max and 1/lambda_min (the
 * last band is cut at 1/lambda_min). Works for every kind; the target is NAN
 * for non-random ones. *out is zeroed first; free it with
 * eeh_irreg_psd_table_destroy (also after a failure). */
eeh_status eeh_irreg_sample_psd(const eeh_params *p, double length_m, int bands_per_octave, eeh_irreg_psd_table *out,
                                eeh_error *err);
void eeh_irreg_psd_table_destroy(eeh_irreg_psd_table *t);

#ifdef __cplusplus
}
#endif
#endif

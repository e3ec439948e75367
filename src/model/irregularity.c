/* irregularity.c: the vertical track irregularity r(s), its target spectra
 * and the project's PRNG.
 *
 * A random sample is a sum of cosines drawn once at create time; because a
 * simulation asks for r(s) at every step for every wheel, it is tabulated on
 * a fine grid with exact slopes and interpolated by cubic Hermite, so
 * eeh_irreg_at costs the same for 64 components as for 10^5. The choices
 * (log-spaced jittered bins, exact bin integrals) are argued in
 * include/eeh/irregularity.h. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "eeh/irregularity.h"
#include "io/textline.h"
#include "util/util.h"

#define PI 3.14159265358979323846

/* ------------------------------------------------------------------ PRNG */

static uint64_t splitmix64(uint64_t *x)
{
    uint64_t z = (*x += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

void eeh_rng_seed(eeh_rng *r, uint64_t seed)
{
    uint64_t x = seed;
    for (int i = 0; i < 4; i++) r->s[i] = splitmix64(&x);
}

uint64_t eeh_rng_next(eeh_rng *r)
{
    uint64_t *s = r->s;
    uint64_t result = rotl(s[1] * 5, 7) * 9;
    uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return result;
}

double eeh_rng_uniform(eeh_rng *r) { return (double)(eeh_rng_next(r) >> 11) * 0x1.0p-53; }

/* --------------------------------------------------------------- spectra */

/* German high-speed (track-parameters.md): S(Om) = A_v Om_c^2 / ((Om^2+Om_r^2)(Om^2+Om_c^2)). */
#define GER_OMC 0.8246
#define GER_OMR 0.0206
#define GER_AV_LOW 4.032e-7  /* m rad */
#define GER_AV_HIGH 1.080e-6 /* m rad */
/* US FRA class 6: S(Om) = 0.25 A_v Om_c^2 / (Om^2 (Om^2 + Om_c^2)). */
#define FRA_OMC 0.8245
#define FRA_AV (0.0339e-4) /* 0.0339 cm^2 rad/m in m^2 rad/m */
/* Chinese TB/T 3352-2014 vertical: S(n) = A / n^k mm^2/(1/m), piecewise. */
static const double chn_break[3] = {0.0187, 0.0474, 0.1533};
static const double chn_A[4] = {1.0544e-5, 3.5588e-3, 1.9784e-2, 3.9488e-4};
static const double chn_k[4] = {3.3891, 1.9271, 1.3643, 3.4516};

int eeh_irreg_kind_is_random(int kind)
{
    return kind == EEH_IRR_GERMAN_LOW || kind == EEH_IRR_GERMAN_HIGH || kind == EEH_IRR_CHINESE ||
           kind == EEH_IRR_FRA6;
}

static int chn_piece(double n)
{
    int i = 0;
    while (i < 3 && n >= chn_break[i]) i++;
    return i;
}

double eeh_irreg_psd(int kind, double n)
{
    if (!eeh_irreg_kind_is_random(kind) || !(n > 0.0) || !isfinite(n)) return NAN;
    double om = 2.0 * PI * n, om2 = om * om;
    switch (kind) {
    case EEH_IRR_GERMAN_LOW:
    case EEH_IRR_GERMAN_HIGH: {
        double av = kind == EEH_IRR_GERMAN_LOW ? GER_AV_LOW : GER_AV_HIGH;
        double S = av * GER_OMC * GER_OMC / ((om2 + GER_OMR * GER_OMR) * (om2 + GER_OMC * GER_OMC));
        return 2.0 * PI * S;
    }
    case EEH_IRR_FRA6: {
        double S = 0.25 * FRA_AV * FRA_OMC * FRA_OMC / (om2 * (om2 + FRA_OMC * FRA_OMC));
        return 2.0 * PI * S;
    }
    case EEH_IRR_CHINESE: {
        int i = chn_piece(n);
        return 1e-6 * chn_A[i] * pow(n, -chn_k[i]); /* mm^2/(1/m) -> m^2/(cycle/m) */
    }
    }
    return NAN;
}

/* atan(b) - atan(a) for 0 <= a <= b without cancellation. */
static double atan_diff(double a, double b) { return atan((b - a) / (1.0 + a * b)); }

/* Integral of A n^-k over [a, b] inside one power-law piece, written so a
 * narrow bin does not lose digits: a^(1-k) expm1((1-k) ln(b/a)) / (1-k). */
static double power_integral(double A, double k, double a, double b)
{
    double e = 1.0 - k;
    if (fabs(e) < 1e-12) return A * log(b / a);
    return A * pow(a, e) * expm1(e * log(b / a)) / e;
}

double eeh_irreg_psd_integral(int kind, double n_lo, double n_hi)
{
    if (!eeh_irreg_kind_is_random(kind) || !(n_lo > 0.0) || !(n_hi >= n_lo) || !isfinite(n_hi)) return NAN;
    if (n_hi == n_lo) return 0.0;
    /* int G dn over [n1, n2] = int S dOmega over [2 pi n1, 2 pi n2] */
    double o1 = 2.0 * PI * n_lo, o2 = 2.0 * PI * n_hi;
    switch (kind) {
    case EEH_IRR_GERMAN_LOW:
    case EEH_IRR_GERMAN_HIGH: {
        /* partial fractions: Om_c^2/((x+r2)(x+c2)) = Om_c^2/(c2-r2) [1/(x+r2) - 1/(x+c2)] */
        double av = kind == EEH_IRR_GERMAN_LOW ? GER_AV_LOW : GER_AV_HIGH;
        double c = av * GER_OMC * GER_OMC / (GER_OMC * GER_OMC - GER_OMR * GER_OMR);
        return c * (atan_diff(o1 / GER_OMR, o2 / GER_OMR) / GER_OMR - atan_diff(o1 / GER_OMC, o2 / GER_OMC) / GER_OMC);
    }
    case EEH_IRR_FRA6: {
        /* Om_c^2/(x (x + c2)) = 1/x - 1/(x + c2) */
        double c = 0.25 * FRA_AV;
        return c * ((o2 - o1) / (o1 * o2) - atan_diff(o1 / FRA_OMC, o2 / FRA_OMC) / FRA_OMC);
    }
    case EEH_IRR_CHINESE: {
        double sum = 0.0, a = n_lo;
        while (a < n_hi) {
            int i = chn_piece(a);
            double b = i < 3 && chn_break[i] < n_hi ? chn_break[i] : n_hi;
            sum += power_integral(chn_A[i], chn_k[i], a, b);
            a = b;
        }
        return 1e-6 * sum;
    }
    }
    return NAN;
}

/* ------------------------------------------------------------ the object */

struct eeh_irreg {
    int kind;            /* eeh_irr_kind */
    /* harmonic, dip, bump */
    double amp;          /* m, amplitude / depth */
    double len;          /* m, wavelength / length */
    double pos;          /* m, dip/bump centre */
    /* random: r = sum a[k] cos(w[k] s + phi[k]) (scale included in a) */
    size_t nc;
    double *a;           /* m */
    double *w;           /* rad/m, 2 pi n_k */
    double *phi;         /* rad */
    /* random: the table over [t_s0, t_s0 + t_nint h]: tab[2j] = r, tab[2j+1] = h dr/ds */
    double t_s0;         /* m */
    double t_h;          /* m */
    double t_inv_h;      /* 1/m */
    size_t t_nint;       /* intervals */
    double *tab;
    /* csv */
    size_t nx;
    double *cx;          /* m, strictly increasing */
    double *cr;          /* m, scale included */
};

#define TABLE_MAX_INTERVALS ((size_t)1 << 23)
#define TABLE_PER_LAMBDA_MIN 20.0 /* grid points per shortest wavelength */

void eeh_irreg_destroy(eeh_irreg *ir)
{
    if (!ir) return;
    free(ir->a);
    free(ir->w);
    free(ir->phi);
    free(ir->tab);
    free(ir->cx);
    free(ir->cr);
    free(ir);
}

int eeh_irreg_kind(const eeh_irreg *ir) { return ir->kind; }

/* The cosine sum and its slope at s0 + j h, j < m, by rotating each
 * component's phasor along the grid (re-anchored with exact cos/sin every
 * BLOCK points, so rounding does not accumulate). Four components at a time
 * keep four independent recurrences in flight. d may be NULL. */
#define BLOCK 256
static void cosine_sum_grid(const eeh_irreg *ir, double s0, double h, size_t m, double *r, double *d)
{
    for (size_t j = 0; j < m; j++) {
        r[j] = 0.0;
        if (d) d[j] = 0.0;
    }
    for (size_t b = 0; b < m; b += BLOCK) {
        size_t len = m - b < BLOCK ? m - b : BLOCK;
        double sb = s0 + (double)b * h;
        double *rb = r + b, *db = d ? d + b : NULL;
        size_t k = 0;
        for (; k + 4 <= ir->nc; k += 4) {
            double c[4], s[4], cr[4], sr[4], a[4], aw[4];
            for (int q = 0; q < 4; q++) {
                double th = ir->w[k + q] * sb + ir->phi[k + q];
                c[q] = cos(th); s[q] = sin(th);
                cr[q] = cos(ir->w[k + q] * h); sr[q] = sin(ir->w[k + q] * h);
                a[q] = ir->a[k + q]; aw[q] = a[q] * ir->w[k + q];
            }
            for (size_t j = 0; j < len; j++) {
                rb[j] += a[0] * c[0] + a[1] * c[1] + a[2] * c[2] + a[3] * c[3];
                if (db) db[j] -= aw[0] * s[0] + aw[1] * s[1] + aw[2] * s[2] + aw[3] * s[3];
                for (int q = 0; q < 4; q++) {
                    double cn = c[q] * cr[q] - s[q] * sr[q];
                    s[q] = s[q] * cr[q] + c[q] * sr[q];
                    c[q] = cn;
                }
            }
        }
        for (; k < ir->nc; k++) {
            double th = ir->w[k] * sb + ir->phi[k];
            double c = cos(th), s = sin(th), cr = cos(ir->w[k] * h), sr = sin(ir->w[k] * h);
            double a = ir->a[k], aw = a * ir->w[k];
            for (size_t j = 0; j < len; j++) {
                rb[j] += a * c;
                if (db) db[j] -= aw * s;
                double cn = c * cr - s * sr;
                s = s * cr + c * sr;
                c = cn;
            }
        }
    }
}

static double cosine_sum(const eeh_irreg *ir, double s, double *slope)
{
    double r = 0.0, d = 0.0;
    for (size_t k = 0; k < ir->nc; k++) {
        double th = ir->w[k] * s + ir->phi[k];
        r += ir->a[k] * cos(th);
        if (slope) d -= ir->a[k] * ir->w[k] * sin(th);
    }
    if (slope) *slope = d;
    return r;
}

/* The smallest component count for a track of length range: the widest
 * bin, n_max (1 - exp(-lr/N)) at the short-wave end, must be <= 1/range,
 * or the sample looks periodic over the track (0 when any count will do). */
static double components_needed(const eeh_params *p, double range)
{
    double n_min = 1.0 / p->irr_lambda_max, n_max = 1.0 / p->irr_lambda_min;
    if (!(range * n_max > 1.0)) return 0.0;
    return log(n_max / n_min) / -log1p(-1.0 / (range * n_max));
}

eeh_status eeh_irreg_components(const eeh_params *p, double range, size_t *count, eeh_error *err)
{
    *count = 0;
    if (!(p->irr_lambda_min > 0.0) || !(p->irr_lambda_max > p->irr_lambda_min))
        return eeh_fail(err, EEH_E_INPUT,
                        "key 'irregularity.lambda_min' = %g m: allowed in (0, irregularity.lambda_max = %g m)",
                        p->irr_lambda_min, p->irr_lambda_max);
    if (p->irr_components < 0)
        return eeh_fail(err, EEH_E_INPUT, "key 'irregularity.components' = %d: allowed >= 1", p->irr_components);
    double need = components_needed(p, range);
    size_t N = (size_t)p->irr_components;
    if (N == 0) { /* auto: 1024 (the sample of every run before auto), doubled until the track fits */
        N = EEH_IRREG_AUTO_COMPONENTS;
        while ((double)N < need - 1e-9 && 2 * N <= EEH_IRREG_MAX_COMPONENTS) N *= 2;
        if ((double)N < need - 1e-9)
            return eeh_fail(err, EEH_E_INPUT,
                            "key 'irregularity.components' = auto: a track of %g m with wavelengths %g-%g m needs "
                            "%.0f components, more than the %d allowed",
                            range, p->irr_lambda_min, p->irr_lambda_max, ceil(need - 1e-9), EEH_IRREG_MAX_COMPONENTS);
    } else if ((double)N < need - 1e-9) {
        return eeh_fail(err, EEH_E_INPUT,
                        "key 'irregularity.components' = %zu: allowed >= %.0f for a track of %g m with wavelengths "
                        "%g-%g m (the widest frequency bin must be below 1/track length, or the sample repeats; "
                        "auto chooses enough)",
                        N, ceil(need - 1e-9), range, p->irr_lambda_min, p->irr_lambda_max);
    }
    *count = N;
    return EEH_OK;
}

/* The random sample's table over the range: TABLE_PER_LAMBDA_MIN points per
 * lambda_min, at most TABLE_MAX_INTERVALS. */
static eeh_status table_intervals(const eeh_params *p, double range, double *nint, eeh_error *err)
{
    double h0 = p->irr_lambda_min / TABLE_PER_LAMBDA_MIN;
    *nint = range > 0.0 ? ceil(range / h0) : 1.0;
    if (*nint > (double)TABLE_MAX_INTERVALS)
        return eeh_fail(err, EEH_E_INPUT,
                        "irregularity: track range %g m is too long for the random sample table "
                        "(at most %zu points of lambda_min/%g = %g m)",
                        range, TABLE_MAX_INTERVALS, TABLE_PER_LAMBDA_MIN, h0);
    return EEH_OK;
}

static eeh_status build_random(eeh_irreg *ir, const eeh_params *p, double s_min, double s_max, eeh_error *err)
{
    double n_min = 1.0 / p->irr_lambda_max, n_max = 1.0 / p->irr_lambda_min, range = s_max - s_min;
    size_t N;
    eeh_status st = eeh_irreg_components(p, range, &N, err);
    if (st != EEH_OK) return st;
    double lr = log(n_max / n_min);
    ir->nc = N;
    ir->a = malloc(N * sizeof *ir->a);
    ir->w = malloc(N * sizeof *ir->w);
    ir->phi = malloc(N * sizeof *ir->phi);
    if (!ir->a || !ir->w || !ir->phi)
        return eeh_fail(err, EEH_E_NOMEM, "irregularity: out of memory for %zu components", N);
    eeh_rng rng;
    eeh_rng_seed(&rng, (uint64_t)p->irr_seed);
    double e0 = n_min;
    for (size_t k = 0; k < N; k++) {
        double e1 = k + 1 == N ? n_max : n_min * exp(lr * (double)(k + 1) / (double)N);
        double u_n = eeh_rng_uniform(&rng), u_phi = eeh_rng_uniform(&rng);
        double I = eeh_irreg_psd_integral(p->irr_kind, e0, e1);
        ir->a[k] = p->irr_scale * sqrt(2.0 * I);
        ir->w[k] = 2.0 * PI * (e0 + u_n * (e1 - e0));
        ir->phi[k] = 2.0 * PI * u_phi;
        e0 = e1;
    }
    /* the table */
    double nint;
    if ((st = table_intervals(p, range, &nint, err)) != EEH_OK) return st;
    ir->t_nint = (size_t)nint;
    ir->t_h = range > 0.0 ? range / nint : p->irr_lambda_min / TABLE_PER_LAMBDA_MIN;
    ir->t_inv_h = 1.0 / ir->t_h;
    ir->t_s0 = s_min;
    size_t nodes = ir->t_nint + 1;
    double *r = malloc(nodes * sizeof *r), *d = malloc(nodes * sizeof *d);
    ir->tab = malloc(2 * nodes * sizeof *ir->tab);
    if (!r || !d || !ir->tab) {
        free(r); free(d);
        return eeh_fail(err, EEH_E_NOMEM, "irregularity: out of memory for a table of %zu points", nodes);
    }
    cosine_sum_grid(ir, s_min, ir->t_h, nodes, r, d);
    for (size_t j = 0; j < nodes; j++) {
        ir->tab[2 * j] = r[j];
        ir->tab[2 * j + 1] = ir->t_h * d[j];
    }
    free(r);
    free(d);
    return EEH_OK;
}

/* -------------------------------------------------------------------- csv */

/* Strip a '#' comment and surrounding blanks, in place. */
static char *trim_line(char *s)
{
    char *hash = strchr(s, '#');
    if (hash) *hash = '\0';
    while (*s == ' ' || *s == '\t') s++;
    size_t n = strlen(s);
    while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\t')) s[--n] = '\0';
    return s;
}

static int parse_row(const char *s, double *x, double *r)
{
    char *end;
    errno = 0;
    *x = strtod(s, &end);
    if (end == s) return 0;
    while (*end == ' ' || *end == '\t') end++;
    if (*end != ',') return 0;
    s = end + 1;
    *r = strtod(s, &end);
    if (end == s) return 0;
    while (*end == ' ' || *end == '\t') end++;
    return *end == '\0';
}

/* A header line is one whose first character cannot start a number. */
static int looks_like_header(const char *s) { return !strchr("0123456789+-.", *s); }

/* One line of at most EEH_IRREG_CSV_MAX_LINE bytes into buf: the line
 * reader every CSV input shares (io/textline.h). */
static int csv_line(FILE *f, const char *path, size_t lineno, char *buf, size_t *bytes, eeh_error *err)
{
    return eeh_text_line(f, path, lineno, "key 'irregularity.file'", buf, EEH_IRREG_CSV_MAX_LINE, bytes,
                         EEH_IRREG_CSV_MAX_BYTES, "a profile", err);
}

eeh_status eeh_irreg_csv_read(FILE *f, const char *path, double scale, double **xs, double **rs, size_t *count,
                              eeh_error *err)
{
    char line[EEH_IRREG_CSV_MAX_LINE + 1];
    size_t lineno = 0, n = 0, ncap = 0, bytes = 0;
    double *cx = NULL, *cr = NULL;
    int seen_content = 0, got;
    eeh_status st = EEH_OK;
    errno = 0;
    flockfile(f);
    while ((got = csv_line(f, path, lineno + 1, line, &bytes, err)) > 0) {
        lineno++;
        char *s = trim_line(line);
        if (*s == '\0') continue;
        if (!seen_content) {
            seen_content = 1;
            if (looks_like_header(s)) continue;
        }
        double x, r;
        if (!parse_row(s, &x, &r)) {
            st = eeh_fail(err, EEH_E_INPUT,
                          "%s:%zu: key 'irregularity.file': expected a row 'x,r' of two numbers in m, got '%.40s'", path,
                          lineno, s);
            break;
        }
        if (!isfinite(x) || !isfinite(r)) {
            st = eeh_fail(err, EEH_E_INPUT, "%s:%zu: key 'irregularity.file': x and r must be finite, got '%.40s'",
                          path, lineno, s);
            break;
        }
        if (n > 0 && !(x > cx[n - 1])) {
            st = eeh_fail(err, EEH_E_INPUT,
                          "%s:%zu: key 'irregularity.file': x = %g m does not increase (previous x = %g m); "
                          "rows must be sorted by x",
                          path, lineno, x, cx[n - 1]);
            break;
        }
        if (n == EEH_IRREG_CSV_MAX_ROWS) {
            st = eeh_fail(err, EEH_E_INPUT, "%s:%zu: key 'irregularity.file': more than %d rows (the limit of a profile)", path,
                          lineno, EEH_IRREG_CSV_MAX_ROWS);
            break;
        }
        if (n == ncap) {
            size_t nc = ncap ? 2 * ncap : 256;
            if (nc > EEH_IRREG_CSV_MAX_ROWS) nc = EEH_IRREG_CSV_MAX_ROWS;
            double *nx = realloc(cx, nc * sizeof *nx);
            if (nx) cx = nx;
            double *nr = nx ? realloc(cr, nc * sizeof *nr) : NULL;
            if (nr) cr = nr;
            if (!nx || !nr) {
                st = eeh_fail(err, EEH_E_NOMEM, "%s: out of memory reading irregularity.file", path);
                break;
            }
            ncap = nc;
        }
        cx[n] = x;
        cr[n] = scale * r;
        n++;
    }
    funlockfile(f);
    if (got < 0) st = err ? err->status : EEH_E_INPUT;
    if (st == EEH_OK && n < 2)
        st = eeh_fail(err, EEH_E_INPUT, "%s:%zu: key 'irregularity.file': needs at least 2 rows 'x,r', found %zu", path,
                      lineno, n);
    if (st != EEH_OK) {
        free(cx);
        free(cr);
        cx = cr = NULL;
        n = 0;
    }
    *xs = cx;
    *rs = cr;
    *count = n;
    return st;
}

static eeh_status build_csv(eeh_irreg *ir, const eeh_params *p, eeh_error *err)
{
    const char *path = p->irr_file;
    if (path[0] == '\0')
        return eeh_fail(err, EEH_E_INPUT, "key 'irregularity.file': required when irregularity.kind = csv");
    FILE *f = fopen(path, "rb");
    if (!f)
        return eeh_fail(err, EEH_E_IO, "key 'irregularity.file' = '%s': cannot open: %s", path, strerror(errno));
    eeh_status st = eeh_irreg_csv_read(f, path, p->irr_scale, &ir->cx, &ir->cr, &ir->nx, err);
    fclose(f);
    return st;
}

/* ------------------------------------------------------------- create/at */

eeh_status eeh_irreg_create(const eeh_params *p, double s_min, double s_max, eeh_irreg **out, eeh_error *err)
{
    *out = NULL;
    if (!isfinite(s_min) || !isfinite(s_max) || s_max < s_min)
        return eeh_fail(err, EEH_E_INPUT, "irregularity: track range [%g, %g] m: allowed finite with s_min <= s_max",
                        s_min, s_max);
    eeh_irreg *ir = calloc(1, sizeof *ir);
    if (!ir) return eeh_fail(err, EEH_E_NOMEM, "irregularity: out of memory");
    ir->kind = p->irr_kind;
    ir->amp = p->irr_amplitude;
    ir->len = p->irr_wavelength;
    ir->pos = p->irr_position;
    eeh_status st = EEH_OK;
    switch (p->irr_kind) {
    case EEH_IRR_NONE:
        break;
    case EEH_IRR_HARMONIC:
    case EEH_IRR_DIP:
    case EEH_IRR_BUMP:
        if (!(ir->len > 0.0) || !isfinite(ir->len))
            st = eeh_fail(err, EEH_E_INPUT, "key 'irregularity.wavelength' = %g m: allowed > 0", ir->len);
        break;
    case EEH_IRR_GERMAN_LOW:
    case EEH_IRR_GERMAN_HIGH:
    case EEH_IRR_CHINESE:
    case EEH_IRR_FRA6:
        st = build_random(ir, p, s_min, s_max, err);
        break;
    case EEH_IRR_CSV:
        st = build_csv(ir, p, err);
        break;
    default:
        st = eeh_fail(err, EEH_E_INPUT, "key 'irregularity.kind' = %d: allowed 0..%d", p->irr_kind, EEH_IRR_CSV);
    }
    if (st != EEH_OK) {
        eeh_irreg_destroy(ir);
        return st;
    }
    *out = ir;
    return EEH_OK;
}

eeh_status eeh_irreg_check(const eeh_params *p, double s_min, double s_max, eeh_error *err)
{
    if (!isfinite(s_min) || !isfinite(s_max) || s_max < s_min)
        return eeh_fail(err, EEH_E_INPUT, "irregularity: track range [%g, %g] m: allowed finite with s_min <= s_max",
                        s_min, s_max);
    if (!eeh_irreg_kind_is_random(p->irr_kind)) return EEH_OK;
    size_t N;
    double nint;
    eeh_status st = eeh_irreg_components(p, s_max - s_min, &N, err);
    return st != EEH_OK ? st : table_intervals(p, s_max - s_min, &nint, err);
}

size_t eeh_irreg_count(const eeh_irreg *ir) { return ir ? ir->nc : 0; }

/* Index i with cx[i] <= s < cx[i+1], for cx[0] <= s < cx[nx-1]. */
static size_t csv_find(const eeh_irreg *ir, double s)
{
    size_t lo = 0, hi = ir->nx - 1;
    while (hi - lo > 1) {
        size_t mid = lo + (hi - lo) / 2;
        if (ir->cx[mid] <= s) lo = mid;
        else hi = mid;
    }
    return lo;
}

/* Evaluate r and (if d) dr/ds. */
static double eval(const eeh_irreg *ir, double s, double *d)
{
    double dd = 0.0, r = 0.0;
    if (isnan(s)) {
        if (d) *d = NAN;
        return NAN;
    }
    switch (ir->kind) {
    case EEH_IRR_HARMONIC: {
        double k = 2.0 * PI / ir->len;
        r = ir->amp * cos(k * s);
        dd = -ir->amp * k * sin(k * s);
        break;
    }
    case EEH_IRR_DIP:
    case EEH_IRR_BUMP: {
        double sign = ir->kind == EEH_IRR_DIP ? 1.0 : -1.0, u = s - ir->pos + 0.5 * ir->len;
        if (u >= 0.0 && u <= ir->len) {
            double k = 2.0 * PI / ir->len;
            r = sign * 0.5 * ir->amp * (1.0 - cos(k * u));
            dd = sign * 0.5 * ir->amp * k * sin(k * u);
        }
        break;
    }
    case EEH_IRR_GERMAN_LOW:
    case EEH_IRR_GERMAN_HIGH:
    case EEH_IRR_CHINESE:
    case EEH_IRR_FRA6: {
        double u = (s - ir->t_s0) * ir->t_inv_h;
        if (u >= 0.0 && u <= (double)ir->t_nint) {
            size_t j = (size_t)u;
            if (j >= ir->t_nint) j = ir->t_nint - 1;
            double t = u - (double)j, t2 = t * t, mt = 1.0 - t;
            const double *q = ir->tab + 2 * j; /* r0, h d0, r1, h d1 */
            r = (1.0 + 2.0 * t) * mt * mt * q[0] + t * mt * mt * q[1] + t2 * (3.0 - 2.0 * t) * q[2] + t2 * (t - 1.0) * q[3];
            if (d)
                dd = ((6.0 * t2 - 6.0 * t) * (q[0] - q[2]) + (3.0 * t2 - 4.0 * t + 1.0) * q[1] + (3.0 * t2 - 2.0 * t) * q[3]) *
                     ir->t_inv_h;
        } else {
            r = cosine_sum(ir, s, d ? &dd : NULL);
        }
        break;
    }
    case EEH_IRR_CSV:
        if (s >= ir->cx[0] && s <= ir->cx[ir->nx - 1]) {
            size_t i = s == ir->cx[ir->nx - 1] ? ir->nx - 2 : csv_find(ir, s);
            double sl = (ir->cr[i + 1] - ir->cr[i]) / (ir->cx[i + 1] - ir->cx[i]);
            r = ir->cr[i] + sl * (s - ir->cx[i]);
            dd = sl;
        }
        break;
    default:
        break;
    }
    if (d) *d = dd;
    return r;
}

double eeh_irreg_at(const eeh_irreg *ir, double s) { return eval(ir, s, NULL); }

double eeh_irreg_slope(const eeh_irreg *ir, double s)
{
    double d;
    eval(ir, s, &d);
    return d;
}

void eeh_irreg_sample(const eeh_irreg *ir, double s0, double h, size_t m, double *r)
{
    if (eeh_irreg_kind_is_random(ir->kind)) {
        cosine_sum_grid(ir, s0, h, m, r, NULL);
        return;
    }
    for (size_t j = 0; j < m; j++) r[j] = eval(ir, s0 + (double)j * h, NULL);
}

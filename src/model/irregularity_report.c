/* irregularity_report.c: the work of `eeh irregularity`: a long sample of
 * the configured irregularity and its Welch PSD against the target, as plain
 * arrays. Writing files and plots belongs to the CLI/report layer. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "eeh/irregularity.h"
#include "model/spectrum.h"

#define SAMPLES_PER_LAMBDA_MIN 4.0  /* Nyquist at 2 / lambda_min: the sample has nothing above 1 / lambda_min */
#define SEGMENT_LAMBDA_MAX 16.0     /* Welch segment >= 16 lambda_max: >= 16 bins in the lowest octave */
#define MAX_SAMPLES ((size_t)1 << 24)

void eeh_irreg_psd_table_destroy(eeh_irreg_psd_table *t)
{
    if (!t) return;
    free(t->rows);
    free(t->x);
    free(t->r);
    memset(t, 0, sizeof *t);
}

static size_t pow2_at_least(size_t n)
{
    size_t m = 1;
    while (m < n) m <<= 1;
    return m;
}

static size_t pow2_at_most(size_t n)
{
    size_t m = 1;
    while (2 * m <= n) m <<= 1;
    return m;
}

eeh_status eeh_irreg_sample_psd(const eeh_params *p, double length_m, int bands_per_octave, eeh_irreg_psd_table *out,
                                eeh_error *err)
{
    memset(out, 0, sizeof *out);
    if (bands_per_octave == 0) bands_per_octave = 3;
    if (bands_per_octave < 1 || bands_per_octave > 48)
        return eeh_fail(err, EEH_E_INPUT, "irregularity PSD: %d bands per octave: allowed 1..48 (0 = 3)", bands_per_octave);
    if (!(p->irr_lambda_min > 0.0) || !(p->irr_lambda_max > p->irr_lambda_min))
        return eeh_fail(err, EEH_E_INPUT,
                        "key 'irregularity.lambda_min' = %g m: allowed in (0, irregularity.lambda_max = %g m)",
                        p->irr_lambda_min, p->irr_lambda_max);
    double dx = p->irr_lambda_min / SAMPLES_PER_LAMBDA_MIN;
    if (!(length_m > 0.0) || !isfinite(length_m) || length_m / dx > (double)(MAX_SAMPLES - 1))
        return eeh_fail(err, EEH_E_INPUT, "irregularity PSD: sample length %g m: allowed in (0, %g] m", length_m,
                        dx * (double)(MAX_SAMPLES - 1));
    size_t ns = (size_t)floor(length_m / dx) + 1;
    size_t seg = pow2_at_least((size_t)ceil(SEGMENT_LAMBDA_MAX * p->irr_lambda_max / dx));
    if (seg > ns) seg = pow2_at_most(ns);
    if (seg < 16)
        return eeh_fail(err, EEH_E_INPUT, "irregularity PSD: sample length %g m: allowed >= %g m (16 samples)", length_m,
                        15.0 * dx);

    /* The sample does not depend on the range given to create (see the
     * header); the degenerate range keeps create's table trivial, and the
     * long sample comes from the exact cosine sum. */
    eeh_irreg *ir = NULL;
    eeh_status st = eeh_irreg_create(p, 0.0, 0.0, &ir, err);
    if (st != EEH_OK) return st;
    out->x = malloc(ns * sizeof *out->x);
    out->r = malloc(ns * sizeof *out->r);
    double *G = malloc((seg / 2 + 1) * sizeof *G);
    if (!out->x || !out->r || !G) {
        free(G);
        eeh_irreg_destroy(ir);
        eeh_irreg_psd_table_destroy(out);
        return eeh_fail(err, EEH_E_NOMEM, "irregularity PSD: out of memory for %zu samples", ns);
    }
    out->n_samples = ns;
    out->dx = dx;
    for (size_t j = 0; j < ns; j++) out->x[j] = (double)j * dx;
    eeh_irreg_sample(ir, 0.0, dx, ns, out->r);
    eeh_irreg_destroy(ir);

    double mean = 0.0, var = 0.0;
    for (size_t j = 0; j < ns; j++) mean += out->r[j];
    mean /= (double)ns;
    for (size_t j = 0; j < ns; j++) var += (out->r[j] - mean) * (out->r[j] - mean);
    out->var_sample = var / (double)ns;

    if ((st = eeh_welch_psd(out->r, ns, dx, seg, G, &out->segments, err)) != EEH_OK) {
        free(G);
        eeh_irreg_psd_table_destroy(out);
        return st;
    }
    out->segment_length = (double)seg * dx;

    int random = eeh_irreg_kind_is_random(p->irr_kind);
    double scale2 = p->irr_scale * p->irr_scale;
    double n_min = 1.0 / p->irr_lambda_max, n_max = 1.0 / p->irr_lambda_min;
    out->var_target = random ? scale2 * eeh_irreg_psd_integral(p->irr_kind, n_min, n_max) : NAN;
    size_t nb = (size_t)ceil(log2(n_max / n_min) * bands_per_octave - 1e-9);
    if (nb < 1) nb = 1;
    out->rows = calloc(nb, sizeof *out->rows);
    if (!out->rows) {
        free(G);
        eeh_irreg_psd_table_destroy(out);
        return eeh_fail(err, EEH_E_NOMEM, "irregularity PSD: out of memory");
    }
    out->n_rows = nb;
    double df = 1.0 / out->segment_length;
    for (size_t b = 0; b < nb; b++) {
        eeh_irreg_psd_row *row = &out->rows[b];
        row->n_lo = n_min * exp2((double)b / bands_per_octave);
        row->n_hi = b + 1 == nb ? n_max : n_min * exp2((double)(b + 1) / bands_per_octave);
        row->n = sqrt(row->n_lo * row->n_hi);
        row->wavelength = 1.0 / row->n;
        size_t k0 = (size_t)ceil(row->n_lo / df), k1 = (size_t)ceil(row->n_hi / df); /* bins [k0, k1) */
        if (b + 1 == nb && (double)k1 * df <= row->n_hi) k1++;                        /* last band: include n_max */
        if (k1 > seg / 2 + 1) k1 = seg / 2 + 1;
        double sum = 0.0;
        for (size_t k = k0; k < k1; k++) sum += G[k];
        row->bins = k1 > k0 ? k1 - k0 : 0;
        row->G_est = row->bins ? sum / (double)row->bins : NAN;
        row->G_target = random ? scale2 * eeh_irreg_psd_integral(p->irr_kind, row->n_lo, row->n_hi) / (row->n_hi - row->n_lo)
                               : NAN;
    }
    free(G);
    return EEH_OK;
}

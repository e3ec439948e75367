/* TEMPORARY until the irregularity module lands: none and harmonic only. */
#include <math.h>
#include <stdlib.h>
#include "eeh/irregularity.h"
struct eeh_irreg { int kind; double A, L; };
eeh_status eeh_irreg_create(const eeh_params *p, double a, double b, eeh_irreg **out, eeh_error *err)
{
    (void)a; (void)b;
    *out = calloc(1, sizeof **out);
    if (!*out) return eeh_fail(err, EEH_E_NOMEM, "oom");
    (*out)->kind = p->irr_kind; (*out)->A = p->irr_amplitude; (*out)->L = p->irr_wavelength;
    return EEH_OK;
}
void eeh_irreg_destroy(eeh_irreg *ir) { free(ir); }
double eeh_irreg_at(const eeh_irreg *ir, double s)
{
    if (ir->kind == EEH_IRR_HARMONIC) return ir->A * cos(2 * 3.14159265358979323846 * s / ir->L);
    return 0;
}

/* modes_lever.c: the public lever-mode entry of eeh/modes.h. */
#include "eeh/modes.h"

#include "model/lever.h"

eeh_status eeh_lever_modes(const eeh_params *p, double f[], int nf, eeh_error *err)
{
    if (nf < 0) return eeh_fail(err, EEH_E_INPUT, "eeh_lever_modes: nf = %d must be >= 0", nf);
    return eeh_lever_freqs(p, f, nf, err);
}

eeh_status eeh_lever_damped_mode(const eeh_params *p, eeh_lever_mode *m, eeh_error *err)
{
    return eeh_lever_mode1(p, m, err);
}

void eeh_lever_band(const eeh_lever_mode *m, double *f_lo, double *f_hi)
{
    *f_lo = m->fn * (1.0 - m->zeta);
    *f_hi = m->fn * (1.0 + m->zeta);
}

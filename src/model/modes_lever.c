/* modes_lever.c: the public lever-mode entry of eeh/modes.h. */
#include "eeh/modes.h"

#include "model/lever.h"

eeh_status eeh_lever_modes(const eeh_params *p, double f[], int nf, eeh_error *err)
{
    if (nf < 0) return eeh_fail(err, EEH_E_INPUT, "eeh_lever_modes: nf = %d must be >= 0", nf);
    return eeh_lever_freqs(p, f, nf, err);
}

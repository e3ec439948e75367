/* eeh/modes.h: natural frequencies of the problem's structures, for
 * `eeh modes` (why a design resonates). The lever part belongs to the EEH
 * module; vehicle and track modes are added here by the core. */
#ifndef EEH_MODES_H
#define EEH_MODES_H

#include "eeh/params.h"
#include "eeh/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* First nf natural frequencies (Hz, ascending) of the problem's lever with
 * the near end held by the rail (pinned: translation fixed, rotation free),
 * the hinge pinned and the far end free, carrying lever.tip_mass; undamped,
 * without the harvester. Same finite elements as the coupled model
 * (lever.elements); f[i] = NAN beyond the model's DOF count. */
eeh_status eeh_lever_modes(const eeh_params *p, double f[], int nf, eeh_error *err);

#ifdef __cplusplus
}
#endif
#endif

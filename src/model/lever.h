/* lever.h: the EEH's part of the assembled system (internal). */
#ifndef EEH_MODEL_LEVER_H
#define EEH_MODEL_LEVER_H

#include <stddef.h>
#include "eeh/params.h"
#include "eeh/status.h"

struct eeh_model;

/* DOFs the EEH adds after the observation node (0 without a lever). */
size_t eeh_lever_ndof(const eeh_params *p);
/* Add the EEH to the system (called in the pattern and in the value pass;
 * m->lever_first_dof, m->coil_dof and m->obs_node are set). Sets tip_dof. */
eeh_status eeh_lever_assemble(struct eeh_model *m, eeh_error *err);
/* C_l in use: given directly, or (B l)^2 / (R_i + R_l). */
double eeh_harvester_Cl(const eeh_params *p);

#endif

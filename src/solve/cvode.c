#include "solve/integrator.h"
eeh_status eeh_cvode_run(const eeh_model *m, const double *q0, const double *P0, const eeh_observer *obs,
                         size_t *steps, eeh_error *err)
{
    (void)m; (void)q0; (void)P0; (void)obs; (void)steps;
    return eeh_fail(err, EEH_E_SOLVER, "cvode: not yet");
}

/* run.c: TEMPORARY stub, replaced by the core simulator. */
#include "eeh/sim.h"
eeh_status eeh_run(const eeh_params *p, eeh_trace *tr, eeh_summary *s, eeh_error *err)
{
    (void)p; (void)tr; (void)s;
    return eeh_fail(err, EEH_E_SOLVER, "simulator not built yet");
}

/* companion.h: the EEH's companion computations of one evaluation
 * (internal): the one-way lever run and the shaker test. */
#ifndef EEH_SIM_COMPANION_H
#define EEH_SIM_COMPANION_H

#include "eeh/params.h"
#include "eeh/sim.h"
#include "eeh/status.h"

/* One-way lever run: the lever alone, its near end driven by the rail
 * motion (z_rail, v_rail, a_rail) and its hinge and coil by the slab motion
 * (z_slab, ...; absent = rigid ground) recorded in `base` (the same problem
 * without the EEH, same solver.dt), over base's time span. Fills the
 * harvester figures of s (tip_vel_rms, power_*, energy, stroke, voltages,
 * stress_max) over [t_win0, t_win1], ref_vel_rms (rms of v_rail - v_slab of
 * the base run: the reference harvester on the undisturbed rail) and
 * *F_rms, the rms of the force the lever would exert on the rail (N), and
 * *F_freq, its centroid angular frequency rms(dF/dt)/rms(F) (rad/s). tr
 * (may be NULL) receives the lever run's channels. k: which harvester of
 * an array (0 = the first; its drive is base's z_rail_k, ... channels). */
eeh_status eeh_oneway_run(const eeh_params *p, const eeh_trace *base, int k, double t_win0, double t_win1,
                          eeh_trace *tr, eeh_summary *s, double *F_rms, double *F_freq, eeh_error *err);

/* The fast exact path of the one-way lever run (sim/oneway_fast.c):
 * eeh.oneway_method = fast, and auto where it applies. The one test of
 * where it applies (a linear lever: resistive circuit, no end stops; and an
 * unconditionally stable Newmark): 1, or 0 with *why (may be NULL) the
 * reason, one phrase. */
int eeh_oneway_fast_applies(const eeh_params *p, const char **why);
/* Newmark's recursion of a linear model without wheels (the decoupled
 * lever of eeh_oneway_run) stepped on its band: the same observer samples
 * as eeh_newmark_run (P and g NULL), equal to round-off. */
struct eeh_model;
struct eeh_observer;
eeh_status eeh_oneway_fast_run(const struct eeh_model *m, const double *q0, const double *v0,
                               const struct eeh_observer *obs, size_t *steps, eeh_error *err);

/* Progress reporting of one run (see eeh_progress_fn). */
typedef struct eeh_progress {
    eeh_progress_fn fn; /* NULL = none */
    void *ctx;
    const char *run;    /* the run's name */
} eeh_progress;

/* eeh_run with progress reports (pg may be NULL). */
eeh_status eeh_run_progress(const eeh_params *p, eeh_trace *tr, eeh_summary *s, const eeh_progress *pg,
                            eeh_error *err);

/* Estimated relative error of a one-way PAF / power (see oneway.c). */
double eeh_oneway_error(const eeh_params *p, double F_rms, double F_freq, double rail_vel_rms);

/* The shaker test (run.kind = shaker): fills shaker_voltage_peak,
 * shaker_rel_amp, shaker_power, voltage_oc_peak, voltage_load_peak, steps. */
eeh_status eeh_shaker_run(const eeh_params *p, eeh_trace *tr, eeh_summary *s, eeh_error *err);

#endif

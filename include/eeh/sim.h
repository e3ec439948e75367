/* eeh/sim.h: run the coupled vehicle-track(-harvester) simulation.
 *
 * Flow: eeh_params -> eeh_model (assembled M, C, K + contacts) -> integrator
 * (Newmark-beta or CVODE) -> eeh_trace (recorded channels) -> eeh_summary
 * (metrics over the evaluation window). Every function here is re-entrant:
 * separate threads may run separate simulations at once. */
#ifndef EEH_SIM_H
#define EEH_SIM_H

#include <stddef.h>
#include "eeh/params.h"
#include "eeh/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Recorded channels of one run: n_samples rows of n_channels columns. */
typedef struct eeh_trace {
    size_t n_samples, n_channels, cap;
    const char *names[48];  /* channel names, e.g. "t", "F_w1" */
    const char *units[48];  /* SI units, e.g. "s", "N" */
    double *data;           /* row-major: data[i * n_channels + c] */
} eeh_trace;

void eeh_trace_free(eeh_trace *tr);
/* A new row at the end of the trace (its n_channels values left for the
 * caller to fill), growing the storage as needed; NULL when out of memory. */
double *eeh_trace_append(eeh_trace *tr);
/* Column index of a channel, or -1. */
int eeh_trace_channel(const eeh_trace *tr, const char *name);
static inline double eeh_trace_at(const eeh_trace *tr, size_t i, int c) { return tr->data[i * tr->n_channels + (size_t)c]; }

/* Summary figures of one evaluation. Every field is listed in
 * eeh_summary_table() with its name, unit and meaning, so studies can refer
 * to any figure by name. NAN = not applicable to this run. */
typedef struct eeh_summary {
    /* vehicle-track */
    double static_wheel_load;  /* N, static wheel-rail force per wheel */
    double force_max;          /* N, max wheel-rail force over the window, all wheels */
    double force_min;          /* N, min wheel-rail force over the window, all wheels */
    double rail_disp_max;      /* m, max downward rail displacement at the observation point */
    double rail_vel_rms;       /* m/s, rail velocity rms at the observation point */
    double rail_acc_rms;       /* m/s^2, rail acceleration rms at the observation point */
    double rail_acc_max;       /* m/s^2, max |rail acceleration| at the observation point */
    double body_acc_rms;       /* m/s^2, car body vertical acceleration rms (centre) */
    double support_force_max;  /* N, max force in the nearest rail pad */
    double contact_lost;       /* 1 if any wheel left the rail in the window, else 0 */
    double loss_samples;       /* 1, samples in the window with a wheel off the rail */
    double window_start;       /* s */
    double window_end;         /* s */
    double steps;              /* 1, time steps taken */
    double wall_time;          /* s, wall-clock time of the whole evaluation */
    /* harvester (NAN without an EEH) */
    double paf;                /* 1, (rms v_tip / rms v_ref)^2 (paper Eq. 18) */
    double paf_rigid;          /* 1, rigid-lever value r_l^2 */
    double power_mean;         /* W, C_l mean(v_tip^2) over the window (Eq. 16) */
    double power_load;         /* W, the load's share R_l/(R_i+R_l) of power_mean */
    double power_peak;         /* W, max instantaneous electrical power */
    double energy;             /* J, electrical energy over the window (one passage) */
    double energy_per_day;     /* J/day, [traffic] trains_per_day x energy (NAN without [traffic]; a study figure) */
    double power_day_mean;     /* W, energy_per_day / 86400 s: the day-average power a sensor can budget on */
    double tip_vel_rms;        /* m/s, far-end velocity rms relative to the coil */
    double ref_vel_rms;        /* m/s, velocity rms of the same harvester on the rail (PAF reference) */
    double ref_power_mean;     /* W, mean power of the reference harvester */
    double stroke;             /* m, max |far-end displacement relative to the coil| */
    double stress_max;         /* Pa, max lever bending stress (section form only) */
    double voltage_oc_peak;    /* V, peak open-circuit voltage B l v (physical harvester) */
    double voltage_load_peak;  /* V, peak load voltage */
    double oneway_error;       /* 1, estimated relative error of a one-way result */
    double lever_f1;           /* Hz, first lever natural frequency (near end held, far end free) */
    /* with / without the EEH (same problem, eeh.mount = none) */
    double noeeh_force_max;    /* N */
    double noeeh_acc_rms;      /* m/s^2 */
    double noeeh_acc_max;      /* m/s^2 */
    double force_increase;     /* 1, force_max / noeeh_force_max - 1 */
    double acc_rms_change;     /* 1, rail_acc_rms / noeeh_acc_rms - 1 */
    double acc_max_change;     /* 1, rail_acc_max / noeeh_acc_max - 1 */
    /* run.kind = shaker */
    double shaker_voltage_peak;/* V, steady-state peak coil voltage */
    double shaker_rel_amp;     /* m, steady-state relative displacement amplitude of the magnet */
    double shaker_power;       /* W, mean electrical power in steady state */
    /* run.kind = analytic */
    double analytic_f;         /* 1, shifted Rastrigin: global minimum 0 at (x, y) = (0.3, -0.7) */
    double analytic_q;         /* 1, robust test objective (analytic.x - analytic.s)^2 */
} eeh_summary;

typedef struct eeh_summary_info {
    const char *name;  /* e.g. "paf" */
    const char *unit;
    size_t offset;     /* offsetof(eeh_summary, field) */
    const char *doc;
} eeh_summary_info;

const eeh_summary_info *eeh_summary_table(size_t *count);
/* Every figure set to NAN ("not computed"). */
void eeh_summary_clear(eeh_summary *s);
/* Value of a figure by name; EEH_E_INPUT for an unknown name. */
eeh_status eeh_summary_get(const eeh_summary *s, const char *name, double *v, eeh_error *err);

/* One run of the model the parameters describe (no companion runs):
 * integrates, records the trace (if tr != NULL) and fills the vehicle-track
 * part of the summary. Most callers want eeh_evaluate below. */
eeh_status eeh_run(const eeh_params *p, eeh_trace *tr, eeh_summary *s, eeh_error *err);

/* A dry build: the parameter checks and the model the parameters describe
 * (track, vehicle, lever, the irregularity with its CSV file), built and
 * discarded without a time step, so the input errors a run meets before
 * its first step come out once, as `eeh simulate` reports them. Studies call
 * it before their first evaluation. run.kind = shaker / analytic: the
 * parameter checks only (no model to build). */
eeh_status eeh_run_check(const eeh_params *p, eeh_error *err);

#ifdef __cplusplus
}
#endif
#endif

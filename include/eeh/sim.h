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

/* Most channels a trace holds: a 16-car train records 2 x 64 wheel
 * channels besides the ~20 others, and an array of harvesters 14 more per
 * harvester after the first (z_rail_k, ..., P_electric_k; at most
 * EEH_MAX_EEH): 128 + 26 + 31 x 14 = 588. */
#define EEH_TRACE_CHANNELS 640
/* grid of eeh_summary.ref_vel_cdf */
#define EEH_SPECTRUM_POINTS 512
#define EEH_SPECTRUM_F_MIN 0.5    /* Hz */
#define EEH_SPECTRUM_F_MAX 5000.0 /* Hz */

/* Recorded channels of one run: n_samples rows of n_channels columns. */
typedef struct eeh_trace {
    size_t n_samples, n_channels, cap;
    const char *names[EEH_TRACE_CHANNELS]; /* channel names, e.g. "t", "F_w1" */
    const char *units[EEH_TRACE_CHANNELS]; /* SI units, e.g. "s", "N" */
    double *data;           /* row-major: data[i * n_channels + c] */
} eeh_trace;

void eeh_trace_destroy(eeh_trace *tr);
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
    /* the wheels as they pass the harvester(s): every wheel of the train
     * while it is within observe.window_margin of a harvester (of the
     * observation point without one), so that a train's or an array's
     * figures see the forces where the EEH acts, not the largest force of
     * a wheel 100 m away (force_max covers every wheel over the window) */
    double force_max_at_eeh;   /* N, max wheel-rail force of the wheels as they pass the harvester(s) */
    double force_min_at_eeh;   /* N, min wheel-rail force of the same */
    double irregularity_components; /* 1, cosine components of the random irregularity sample
                                     * (irregularity.components, auto resolved); NAN for other kinds */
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
    double energy;             /* J, electrical energy over the window: one passage of the train (vehicle.cars) */
    double energy_per_car;     /* J, energy / vehicle.cars: the passage energy per car of the train */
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
    double lever_zeta;         /* 1, damping ratio of the first damped lever mode with its harvester, rail and
                                * slab held (eeh_lever_damped_mode, eeh/modes.h) */
    double lever_modal_mass;   /* kg, modal mass of the first lever mode referred to the far end */
    double band_share;         /* 1, share of the PAF reference's velocity variance in the lever's half-power
                                * band f_n (1 +- zeta) (eeh_lever_band) */
    /* with / without the EEH (same problem, eeh.mount = none) */
    double noeeh_force_max;    /* N */
    double noeeh_acc_rms;      /* m/s^2 */
    double noeeh_acc_max;      /* m/s^2 */
    double force_increase;     /* 1, force_max / noeeh_force_max - 1 */
    double noeeh_force_max_at_eeh; /* N, force_max_at_eeh of the run without the EEH */
    double force_increase_at_eeh;  /* 1, force_max_at_eeh / noeeh_force_max_at_eeh - 1 */
    double acc_rms_change;     /* 1, rail_acc_rms / noeeh_acc_rms - 1 */
    double acc_max_change;     /* 1, rail_acc_max / noeeh_acc_max - 1 */
    double companion_contact_lost; /* 1 if a companion run (no-EEH, PAF reference) lost contact in the window */
    /* run.kind = shaker */
    double shaker_voltage_peak;/* V, steady-state peak coil voltage */
    double shaker_rel_amp;     /* m, steady-state relative displacement amplitude of the magnet */
    double shaker_power;       /* W, mean electrical power in steady state */
    /* run.kind = analytic */
    double analytic_f;         /* 1, shifted Rastrigin: global minimum 0 at (x, y) = (0.3, -0.7) */
    double analytic_q;         /* 1, robust test objective (analytic.x - analytic.s)^2 */
    /* arrays of harvesters (eeh.count, eeh.positions): the harvester figures
     * above are then over the array: power_mean, power_load, energy and
     * ref_power_mean the totals, tip_vel_rms and ref_vel_rms the rms over
     * every harvester's samples (so paf is the array's total power over the
     * reference array's), power_peak, stroke, voltages and stress_max the
     * largest of any harvester, oneway_error the largest estimate */
    double eeh_count;          /* 1, harvesters in the array (NAN without an EEH) */
    double array_length;       /* m, track the array equips: count x pitch (listed positions: x the mean gap;
                                * one harvester: track.spacing, one per fastener) */
    double energy_per_eeh;     /* J, energy / eeh_count */
    double energy_per_metre;   /* J/m, energy / array_length: one passage, per metre of equipped track */
    /* the device (docs/model.md, "Fatigue", "End stops"); NAN when p does not ask for it */
    double fatigue_damage;     /* 1, Miner's damage of one passage at the lever's hinge (rainflow, ASTM E1049-85;
                                * lever.material); over an array the most damaged lever's */
    double stress_range_max;   /* Pa, largest rainflow stress range at the hinge in the window */
    double damage_per_day;     /* 1/day, [traffic] trains_per_day x fatigue_damage (a study figure) */
    double life_years;         /* year, 1 / (365.25 damage_per_day), at most EEH_LIFE_YEARS_MAX = 1e6 */
    double energy_stored;      /* J, energy into the storage behind the diode bridge over the window: integral of
                                * V_store |I| (harvester.circuit = bridge; an array's total) */
    double store_v_end;        /* V, storage voltage at the end of the window (an array's lowest) */
    double conversion_efficiency; /* 1, energy_stored / the energy the same EMF gives a matched resistor,
                                * integral of (B l v_rel)^2 / (4 R_i) over the window */
    double energy_stored_per_day; /* J/day, [traffic] trains_per_day x energy_stored (a study figure) */
    double measurements_per_day; /* 1/day, (daily energy - 86400 node.standby_power) / node.measurement_energy,
                                * the daily energy energy_stored_per_day with the bridge, else the load's share
                                * of energy_per_day (a study figure with [traffic] and node.measurement_energy > 0) */
    double stop_impacts;       /* 1, contacts with the end stops in the window (onsets; over an array the total) */
    double stop_force_max;     /* N, max |end-stop force| in the window */
    /* per harvester (k = 0..n_eeh-1, k = 0 at the observation point); not
     * in eeh_summary_table (studies take the figures above); summary.json
     * has them as arrays under "eeh" */
    int n_eeh;                          /* 0 without an EEH */
    double eeh_x[EEH_MAX_EEH];          /* m, offset from the observation point */
    double eeh_power_mean[EEH_MAX_EEH]; /* W */
    double eeh_energy[EEH_MAX_EEH];     /* J */
    double eeh_paf[EEH_MAX_EEH];        /* 1, (tip_vel_rms / ref_vel_rms)^2 of that harvester */
    double eeh_stroke[EEH_MAX_EEH];     /* m */
    double eeh_tip_vel_rms[EEH_MAX_EEH];/* m/s */
    double eeh_ref_vel_rms[EEH_MAX_EEH];/* m/s, the reference harvester on the rail at the same place */
    /* the wheels as they pass harvester k (within observe.window_margin of
     * it; with an EEH, k < n_eeh): as force_max_at_eeh, per harvester */
    double eeh_force_max_at[EEH_MAX_EEH];       /* N */
    double eeh_noeeh_force_max_at[EEH_MAX_EEH]; /* N, the same wheels without the EEH */
    double eeh_force_increase_at[EEH_MAX_EEH];  /* 1 */
    /* per car of the train (c = 0 the lead car; n_cars = vehicle.cars, 0
     * for runs without a vehicle): its wheels as they pass the harvester(s),
     * as force_max_at_eeh; summary.json has them as arrays under "cars" */
    int n_cars;
    double car_force_max_at_eeh[EEH_MAX_CARS];       /* N */
    double car_force_min_at_eeh[EEH_MAX_CARS];       /* N */
    double car_noeeh_force_max_at_eeh[EEH_MAX_CARS]; /* N */
    double car_force_increase_at_eeh[EEH_MAX_CARS];  /* 1 */
    /* the cumulative spectrum of the harvester velocity of a PAF reference
     * run (eeh.mount = rail: harvester 0's; mount = none: the rail's
     * velocity relative to the slab at the observation point, what the
     * reference sees one-way) over the window: ref_vel_cdf[j] (1) = the
     * share of its variance up to frequency f_j (Hz, geometric from
     * EEH_SPECTRUM_F_MIN to EEH_SPECTRUM_F_MAX in EEH_SPECTRUM_POINTS
     * points); NAN for other runs. Not in eeh_summary_table: band_share
     * is read from it */
    double ref_vel_cdf[EEH_SPECTRUM_POINTS];
} eeh_summary;

typedef struct eeh_summary_info {
    const char *name;  /* e.g. "paf" */
    const char *unit;
    size_t offset;     /* offsetof(eeh_summary, field) */
    const char *doc;
} eeh_summary_info;

const eeh_summary_info *eeh_summary_table(size_t *count);

/* Validity of a run's figures. A run is invalid when a wheel left the rail
 * in the evaluation window (contact_lost, or companion_contact_lost: the
 * PAF and the with/without figures then come from a run that lost
 * contact): its figures describe a vehicle partly in flight, not a train on
 * its track. Figures that do not apply (NAN) count as valid. The warnings
 * say why, one line each (no newline, at most EEH_WARNING_LEN - 1 chars);
 * eeh_summary_warnings returns how many there are (it fills at most max). */
#define EEH_WARNING_LEN 240
int eeh_summary_valid(const eeh_summary *s);
size_t eeh_summary_warnings(const eeh_summary *s, char (*w)[EEH_WARNING_LEN], size_t max);
/* Every figure set to NAN ("not computed"). */
void eeh_summary_clear(eeh_summary *s);
/* Value of a figure by name; EEH_E_INPUT for an unknown name. */
eeh_status eeh_summary_get(const eeh_summary *s, const char *name, double *v, eeh_error *err);

/* Limit on the length of a track run: at most EEH_MAX_STEPS output steps
 * ceil(t_end / solver.dt) per run (ten million: ~2 GB of recorded trace for
 * a lever run, ~10 min of wall time at the ~2e4 steps/s measured on the
 * default track). The simulated time t_end itself is limited like
 * solver.duration (its registry maximum, 1000 s), also when it is derived
 * from the travel and vehicle.speed. */
#define EEH_MAX_STEPS 1e7

/* The time plan of one track evaluation, before anything is built. */
typedef struct eeh_run_plan {
    double t_end;          /* s, simulated time of each run */
    double t_win0, t_win1; /* s, evaluation window */
    double travel;         /* m, front-wheel travel of the run-in, window and train length (first to last axle) */
    double x_front0;       /* m, front wheel at t = 0 (track coordinate) */
    double rail_x0, rail_x1; /* m, rail span before rounding out to supports */
    double steps;          /* 1, output steps of one run, ceil(t_end / solver.dt) */
    int runs;              /* 1, runs of one evaluation: the run and its companion runs */
    double dofs;           /* 1, DOFs of the coupled model (estimate, for cost estimates) */
    double seconds;        /* s, wall-time estimate of the evaluation: steps x DOFs x runs x
                            * EEH_SECONDS_PER_DOF_STEP (the lever-only one-way run neglected) */
    double channels;       /* 1, recorded channels of a run (an upper bound of src/observe/record.c's list) */
    double trace_bytes;    /* B, memory of one run's recorded trace: channels x 8 B x the sample capacity
                            * (steps + 1 rounded up to 4096 x 2^k, eeh_trace_append's doubling); at most
                            * solver.max_memory */
    /* resolution (docs/model.md, "Resolution"): the frequencies solver.dt must resolve */
    double f_contact;      /* Hz, wheelset on its contact spring sqrt(k_h / m_w) / (2 pi); NAN without wheel DOFs */
    double f_excite;       /* Hz, highest excitation: support passing V / s, irregularity V / lambda */
    double f_lever;        /* Hz, first lever frequency; NAN without a lever */
    int lever_stiff;       /* 1: f_lever >= EEH_LEVER_STIFF x max(f_contact, f_excite), not checked */
    double dt_max;         /* s, the largest solver.dt the criteria allow */
    /* the irregularity: the meshed rail (rounded out to supports), from the observation point */
    double irr_s0, irr_s1; /* m, the range the irregularity covers */
    int irr_components;    /* 1, components of a random sample (irregularity.components, auto resolved for
                            * this track); 0 for the other kinds */
} eeh_run_plan;

/* Resolution criteria of a track run (chosen from the convergence study in
 * docs/model.md): solver.dt must give at least EEH_STEPS_PER_PERIOD steps
 * per period of the wheelset-on-contact frequency, of the highest
 * excitation frequency (support passing, the irregularity's shortest
 * wavelength) and of the lever's first frequency, unless the lever is
 * stiff (f_lever >= EEH_LEVER_STIFF x the others: it then follows the rail
 * quasi-statically). At 12 steps the PAF, power, forces and velocities are
 * within 0.7 % of the converged values at 300 and 350 km/h (10 steps:
 * 0.97 %). */
#define EEH_STEPS_PER_PERIOD 12.0
#define EEH_LEVER_STIFF 5.0

/* The plan of a run.kind = track evaluation, with the limits checked:
 * EEH_E_INPUT naming vehicle.speed (derived run time), solver.duration or
 * solver.dt, the derived time or steps and the limit, when the run would be
 * longer than allowed; EEH_E_INPUT naming solver.dt, the criterion and
 * dt_max when the step does not resolve the model. Other run kinds:
 * steps = 0, runs = 0. */
eeh_status eeh_run_plan_get(const eeh_params *p, eeh_run_plan *plan, eeh_error *err);

/* Progress of a run's time loop, called about every EEH_PROGRESS_STEPS
 * output steps: run names the run ("lever run", "no-EEH companion run",
 * "PAF reference run", "run"), t and t_end its simulated time so far and in
 * all (s). Called from the thread that runs the simulation; an evaluator
 * with a progress callback runs its companion runs one after the other, so
 * the callback need not be thread-safe. */
typedef void (*eeh_progress_fn)(void *ctx, const char *run, double t, double t_end);
#define EEH_PROGRESS_STEPS 1000

/* Assumed CPU cost of the Newmark time loop per DOF and output step (s),
 * for the estimate a long run prints before it starts: measured 4.4e-8 s on
 * the default problem (3 runs x 3888 steps, ~1240 DOFs, 0.64 s user time)
 * and 3.6e-8 s at vehicle.speed = 1 m/s (3 x 324000 steps, 44 s). A loaded
 * machine takes longer in wall time; CVODE costs more per output step. */
#define EEH_SECONDS_PER_DOF_STEP 5e-8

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

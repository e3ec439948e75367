/* harvest.h: the harvester figures over the evaluation window, accumulated
 * sample by sample (internal). Shared by the recorder (coupled runs) and
 * the one-way lever run, so both reduce the same channels the same way. */
#ifndef EEH_OBSERVE_HARVEST_H
#define EEH_OBSERVE_HARVEST_H

#include <stddef.h>

#include "eeh/params.h"
#include "eeh/sim.h"
#include "model/lever.h"
#include "observe/rainflow.h"

typedef struct eeh_harv_acc {
    double t0, t1;      /* s, window */
    size_t n;           /* samples in the window */
    double v2;          /* m^2/s^2, sum of v_rel^2 */
    double psum;        /* W, sum of power samples */
    double pmax;        /* W */
    double energy;      /* J, trapezoidal integral of the power over the window */
    double zmax;        /* m, max |z_rel| */
    double uoc, uload;  /* V, max |voltage| */
    double mmax;        /* N m, max |bending moment| */
    double tprev, pprev;/* s, W: previous window sample */
    /* the device figures (eeh_harv_acc_device) */
    int fatigue;        /* 1: rainflow of the hinge stress (lever.material, a section modulus) */
    double W;           /* m^3, section modulus */
    eeh_rainflow rf;    /* of the hinge bending stress (Pa) over the window */
    eeh_miner mi;       /* its Miner sum */
    const eeh_params *stops; /* the end stops' parameters (harvester.stroke_limit > 0), else NULL */
    double impacts;     /* 1, contact onsets in the window */
    double fstop;       /* N, max |stop force| */
    int in_contact;
    int bridge;         /* 1: the storage figures (harvester.circuit = bridge) */
    double R_i;         /* ohm, coil resistance (the matched load of the efficiency's reference) */
    double estore, ematch; /* J: trapezoidal integrals of V_store |I| and u_oc^2 / (4 R_i) */
    double vend;        /* V, the last window sample's storage voltage */
    double sprev, mprev;/* W: previous window samples of both */
} eeh_harv_acc;

void eeh_harv_acc_init(eeh_harv_acc *a, double t_win0, double t_win1);
/* The device figures p asks for: fatigue (rainflow of the hinge stress,
 * Miner's sum) and the end-stop figures. Without it, or when p asks for
 * neither, those figures are NAN. The parameters must outlive a. */
void eeh_harv_acc_device(eeh_harv_acc *a, const eeh_params *p);
/* Add one sample (ignored outside the window). */
void eeh_harv_acc_add(eeh_harv_acc *a, double t, const eeh_harv_sample *hs);
/* tip_vel_rms, power_mean, power_load, power_peak, energy, stroke,
 * voltage_oc_peak, voltage_load_peak, stress_max; fatigue_damage,
 * stress_range_max, stop_impacts, stop_force_max; energy_stored,
 * store_v_end, conversion_efficiency. Frees the rainflow
 * stack (a is then finished: eeh_harv_acc_free is a no-op). */
void eeh_harv_acc_finish(eeh_harv_acc *a, const eeh_params *p, eeh_summary *s);
/* Frees what an unfinished accumulator holds (error paths). */
void eeh_harv_acc_free(eeh_harv_acc *a);

/* The S-N curve of p's lever (lever.material; docs/model.md, "Fatigue"):
 * 1 and *sn when the fatigue figures apply (eeh.mount = lever, a section
 * modulus, a material), else 0. */
int eeh_harv_sn(const eeh_params *p, eeh_sn_curve *sn);
/* Years per day of traffic (365.25 days) and the longest life reported
 * (a lever whose every stress range is below the endurance limit takes no
 * damage; its life_years is this ceiling, not infinity, so constraints on
 * it stay finite). */
#define EEH_DAYS_PER_YEAR 365.25
#define EEH_LIFE_YEARS_MAX 1e6
/* damage_per_day and life_years of s from its fatigue_damage and the
 * trains per day (NAN-safe: NAN in, NAN out). */
void eeh_harv_traffic(double trains_per_day, eeh_summary *s);
/* and energy_stored_per_day = trains_per_day x energy_stored. */
/* measurements_per_day of s (after eeh_harv_traffic and energy_per_day)
 * from p's node (NAN without node.measurement_energy). */
void eeh_harv_node(const eeh_params *p, eeh_summary *s);
/* life_years of a damage per day (1/day): 1 / (365.25 d), at most
 * EEH_LIFE_YEARS_MAX; NAN for NAN. */
double eeh_harv_life_years(double damage_per_day);

/* The harvester figures of an array from those of its n harvesters
 * (per[k]: the fields eeh_harv_acc_finish fills, and ref_vel_rms when
 * with_ref; all over the same window, so with equal sample counts): the
 * per-harvester arrays of s (eeh_x from x, m), and the array's figures
 * (eeh/sim.h: totals, rms over all samples, largest peaks). n = 1 copies
 * the single harvester's figures as they are. */
void eeh_harv_array(const eeh_summary *per, int n, const double *x, int with_ref, eeh_summary *s);
/* eeh_count, array_length, energy_per_eeh, energy_per_metre of s from its
 * energy and the array's layout. */
void eeh_harv_array_figures(const eeh_params *p, eeh_summary *s);

#endif

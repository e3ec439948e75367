/* summary.c: the table of summary figures (name, unit, meaning), so a study
 * or a report can refer to any figure by name. */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "eeh/sim.h"

#define S(f, unit, doc) {#f, unit, offsetof(eeh_summary, f), doc}
static const eeh_summary_info table[] = {
    S(static_wheel_load, "N", "static wheel-rail force per wheel"),
    S(force_max, "N", "max wheel-rail force over the window, all wheels"),
    S(force_min, "N", "min wheel-rail force over the window, all wheels"),
    S(rail_disp_max, "m", "max downward rail displacement at the observation point"),
    S(rail_vel_rms, "m/s", "rail velocity rms at the observation point"),
    S(rail_acc_rms, "m/s^2", "rail acceleration rms at the observation point"),
    S(rail_acc_max, "m/s^2", "max |rail acceleration| at the observation point"),
    S(body_acc_rms, "m/s^2", "car body vertical acceleration rms"),
    S(support_force_max, "N", "max force in the rail pad nearest the observation point"),
    S(force_max_at_eeh, "N", "max wheel-rail force of the wheels as they pass the harvester(s): every wheel while "
                             "within observe.window_margin of a harvester (the observation point without one)"),
    S(force_min_at_eeh, "N", "min wheel-rail force of the wheels as they pass the harvester(s)"),
    S(irregularity_components, "1", "cosine components of the random irregularity sample (irregularity.components, "
                                    "auto resolved)"),
    S(contact_lost, "1", "1 if a wheel left the rail in the window"),
    S(loss_samples, "1", "samples in the window with a wheel off the rail"),
    S(window_start, "s", "start of the evaluation window"),
    S(window_end, "s", "end of the evaluation window"),
    S(steps, "1", "time steps taken"),
    S(wall_time, "s", "wall-clock time of the evaluation"),
    S(paf, "1", "power amplification factor (rms v_tip / rms v_ref)^2, paper Eq. 18"),
    S(paf_rigid, "1", "rigid-lever PAF, r_l^2"),
    S(power_mean, "W", "mean electrical power over the window, C_l mean(v^2) (paper Eq. 16)"),
    S(power_load, "W", "mean power delivered to the load resistance"),
    S(power_peak, "W", "peak instantaneous electrical power"),
    S(energy, "J", "electrical energy over the window: one passage of the train (vehicle.cars cars; with cars = 8 the energy per passage of an 8-car train)"),
    S(energy_per_car, "J", "energy / vehicle.cars: the passage energy per car (energy itself for one car; for a train it differs from one car's energy by how much the cars' responses interact)"),
    S(energy_per_day, "J/day", "[traffic] trains_per_day x energy; aggregated with mean over [scenarios]: the energy delivered per day (study figure, null outside a study with [traffic])"),
    S(power_day_mean, "W", "energy_per_day / 86400 s: the day-average power (study figure, with [traffic])"),
    S(tip_vel_rms, "m/s", "far-end velocity rms relative to the coil"),
    S(ref_vel_rms, "m/s", "rail velocity rms with the same harvester on the rail (PAF reference)"),
    S(ref_power_mean, "W", "mean power of the reference harvester on the rail"),
    S(stroke, "m", "max |far-end displacement relative to the coil|"),
    S(stress_max, "Pa", "max lever bending stress (section form)"),
    S(voltage_oc_peak, "V", "peak open-circuit voltage"),
    S(voltage_load_peak, "V", "peak load voltage"),
    S(oneway_error, "1", "estimated relative error of a one-way result"),
    S(lever_f1, "Hz", "first lever natural frequency"),
    S(lever_zeta, "1", "damping ratio of the first damped lever mode with its harvester (rail and slab held; "
                       "docs/eeh-coupling.md)"),
    S(lever_modal_mass, "kg", "modal mass of the first lever mode referred to the far end (mass-normalised mode)"),
    S(band_share, "1", "share of the PAF reference's rail-velocity variance inside the lever's half-power band "
                       "f_n (1 +- lever_zeta)"),
    S(noeeh_force_max, "N", "max wheel-rail force without the EEH"),
    S(noeeh_acc_rms, "m/s^2", "rail acceleration rms without the EEH"),
    S(noeeh_acc_max, "m/s^2", "max |rail acceleration| without the EEH"),
    S(force_increase, "1", "relative increase of the max wheel-rail force caused by the EEH (every wheel over the "
                           "window: for a train or an array see force_increase_at_eeh)"),
    S(noeeh_force_max_at_eeh, "N", "force_max_at_eeh without the EEH"),
    S(force_increase_at_eeh, "1", "relative increase of the max wheel-rail force at the harvester(s) caused by the "
                                  "EEH: force_max_at_eeh / noeeh_force_max_at_eeh - 1 (for a train or an array the "
                                  "figure to read; force_increase covers every wheel over the whole window)"),
    S(acc_rms_change, "1", "relative change of the rail acceleration rms caused by the EEH"),
    S(acc_max_change, "1", "relative change of the max rail acceleration caused by the EEH"),
    S(companion_contact_lost, "1", "1 if a companion run (no-EEH, PAF reference) lost contact in the window"),
    S(shaker_voltage_peak, "V", "steady-state peak coil voltage (shaker test)"),
    S(shaker_rel_amp, "m", "steady-state relative displacement amplitude of the magnet (shaker test)"),
    S(shaker_power, "W", "mean electrical power in steady state (shaker test)"),
    S(analytic_f, "1", "analytic test objective (shifted Rastrigin, global minimum 0 at (0.3, -0.7))"),
    S(analytic_q, "1", "analytic robust test objective (analytic.x - analytic.s)^2, s set per scenario"),
    S(eeh_count, "1", "harvesters in the array (eeh.count, or eeh.positions); over an array, power and energy are "
                      "totals, PAF total over reference total, peaks and stroke the largest (docs/model.md)"),
    S(array_length, "m", "track the array equips: eeh_count x eeh.pitch (listed positions: x their mean gap; one "
                         "harvester: track.spacing)"),
    S(energy_per_eeh, "J", "energy per harvester, energy / eeh_count (one passage)"),
    S(energy_per_metre, "J/m", "energy per metre of equipped track, energy / array_length (one passage)"),
    S(fatigue_damage, "1", "Miner's damage of one passage at the lever's hinge: rainflow-counted (ASTM E1049-85) "
                           "bending stress ranges on the lever.material S-N curve (over an array the most damaged "
                           "lever's; null without a material or a section modulus)"),
    S(stress_range_max, "Pa", "largest rainflow stress range at the lever's hinge in the window"),
    S(damage_per_day, "1/day", "[traffic] trains_per_day x fatigue_damage; aggregated with mean over [scenarios]: the "
                               "traffic mix's Miner sum per day (study figure, with [traffic])"),
    S(life_years, "year", "lever fatigue life 1 / (365.25 damage_per_day), at most 1e6 (no damage); over "
                          "[scenarios] from the aggregated damage_per_day (study figure, with [traffic])"),
    S(energy_stored, "J", "energy into the storage behind the diode bridge in the window, the integral of V_store |I| "
                          "(harvester.circuit = bridge; the capacitor's leakage included; an array's total)"),
    S(store_v_end, "V", "storage voltage at the end of the window (harvester.circuit = bridge)"),
    S(conversion_efficiency, "1", "energy_stored over the energy the same EMF gives a matched resistor, the integral of "
                                  "(B l v_rel)^2 / (4 R_i) over the window (harvester.circuit = bridge)"),
    S(energy_stored_per_day, "J/day", "[traffic] trains_per_day x energy_stored; aggregated with mean over [scenarios] "
                                      "(study figure, with [traffic])"),
    S(measurements_per_day, "1/day", "measurements a day the sensor node can afford: (daily energy - 86400 s x "
                                     "node.standby_power) / node.measurement_energy, the daily energy "
                                     "energy_stored_per_day with the bridge, else the load's share of energy_per_day "
                                     "(study figure, with [traffic] and node.measurement_energy > 0; negative: the "
                                     "harvest does not cover the standby)"),
    S(stop_impacts, "1", "contacts of the far end with the end stops in the window (harvester.stroke_limit; over an "
                         "array the total)"),
    S(stop_force_max, "N", "max |end-stop force| in the window (harvester.stroke_limit)"),
};

const eeh_summary_info *eeh_summary_table(size_t *count)
{
    if (count) *count = sizeof table / sizeof table[0];
    return table;
}

void eeh_summary_clear(eeh_summary *s)
{
    memset(s, 0, sizeof *s);
    for (size_t i = 0; i < sizeof table / sizeof table[0]; i++) *(double *)((char *)s + table[i].offset) = NAN;
    /* the per-harvester and per-car forces at the harvester: NAN until measured (one-way: no with/without) */
    for (int k = 0; k < EEH_MAX_EEH; k++)
        s->eeh_force_max_at[k] = s->eeh_noeeh_force_max_at[k] = s->eeh_force_increase_at[k] = NAN;
    for (int c = 0; c < EEH_MAX_CARS; c++)
        s->car_force_max_at_eeh[c] = s->car_force_min_at_eeh[c] = s->car_noeeh_force_max_at_eeh[c] =
            s->car_force_increase_at_eeh[c] = NAN;
    for (int j = 0; j < EEH_SPECTRUM_POINTS; j++) s->ref_vel_cdf[j] = NAN;
}

eeh_status eeh_summary_get(const eeh_summary *s, const char *name, double *v, eeh_error *err)
{
    for (size_t i = 0; i < sizeof table / sizeof table[0]; i++)
        if (strcmp(table[i].name, name) == 0) {
            *v = *(const double *)((const char *)s + table[i].offset);
            return EEH_OK;
        }
    return eeh_fail(err, EEH_E_INPUT, "unknown summary figure '%s'", name);
}

int eeh_summary_valid(const eeh_summary *s) { return !(s->contact_lost > 0) && !(s->companion_contact_lost > 0); }

size_t eeh_summary_warnings(const eeh_summary *s, char (*w)[EEH_WARNING_LEN], size_t max)
{
    size_t n = 0;
    if (s->contact_lost > 0) {
        if (n < max)
            snprintf(w[n], EEH_WARNING_LEN,
                     "contact lost: a wheel left the rail in %.0f samples of the evaluation window [%.4g, %.4g] s "
                     "(min wheel-rail force %.4g N); the figures do not describe a train running on its track",
                     s->loss_samples, s->window_start, s->window_end, s->force_min);
        n++;
    }
    if (s->companion_contact_lost > 0 && !(s->contact_lost > 0)) {
        if (n < max)
            snprintf(w[n], EEH_WARNING_LEN,
                     "contact lost in a companion run (no-EEH or PAF reference) in the evaluation window; the PAF "
                     "and the with/without figures do not describe a train running on its track");
        n++;
    }
    return n;
}

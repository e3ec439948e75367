/* harvest.c: harvester window figures (see harvest.h).
 *
 * power_mean is the mean electrical power over the window (paper Eq. 16:
 * C_l mean(v^2) with L = 0; (R_i + R_l) mean(I^2) with a coil inductance).
 * power_load is the load's share R_l / (R_i + R_l) of it, in both harvester
 * forms: with C_l given directly, harvester.R_internal and R_load still say
 * how the circuit splits it (defaults 1 : 1, the matched load at which the
 * paper's Sec. 4.3 optimum lies). */
#include "observe/harvest.h"

#include <math.h>

void eeh_harv_acc_init(eeh_harv_acc *a, double t_win0, double t_win1)
{
    *a = (eeh_harv_acc){0};
    a->t0 = t_win0;
    a->t1 = t_win1;
    a->tprev = NAN;
}

/* the stress-range reference of the codes: ds_c at 2e6 cycles */
#define SN_N_REF 2e6

int eeh_harv_sn(const eeh_params *p, eeh_sn_curve *sn)
{
    if (!eeh_lever_has_stress(p) || p->lever_material == EEH_MAT_NONE) return 0;
    double m, dsc, lim;
    switch (p->lever_material) {
    case EEH_MAT_STEEL: /* EN 1993-1-9: detail category 160, m = 3, ds_D at 5e6 cycles */
        m = 3.0, dsc = 160e6, lim = pow(2.0 / 5.0, 1.0 / 3.0) * 160e6;
        break;
    case EEH_MAT_ALUMINIUM: /* EN 1999-1-3: detail category 140-7, ds_D at 5e6 cycles */
        m = 7.0, dsc = 140e6, lim = pow(2.0 / 5.0, 1.0 / 7.0) * 140e6;
        break;
    default:
        m = p->sn_m, dsc = p->sn_dsigma_c, lim = p->sn_limit;
        break;
    }
    sn->m = m;
    sn->C = dsc * pow(SN_N_REF, 1.0 / m);
    sn->limit = lim;
    return 1;
}

void eeh_harv_acc_device(eeh_harv_acc *a, const eeh_params *p)
{
    eeh_sn_curve sn;
    if (eeh_harv_sn(p, &sn)) {
        double EI, mu;
        eeh_lever_section(p, &EI, &mu, &a->W);
        a->fatigue = 1;
        a->mi = (eeh_miner){.sn = sn};
        eeh_rainflow_init(&a->rf, eeh_miner_sink, &a->mi);
    }
    if (eeh_attach_features(p) & EEH_ATT_STOPS) a->stops = p;
    if (eeh_lever_has_bridge(p)) {
        a->bridge = 1;
        a->R_i = p->R_internal;
    }
}

void eeh_harv_acc_free(eeh_harv_acc *a)
{
    if (a->fatigue) eeh_rainflow_free(&a->rf);
}

void eeh_harv_acc_add(eeh_harv_acc *a, double t, const eeh_harv_sample *hs)
{
    if (t < a->t0 - 1e-12 || t > a->t1 + 1e-12) return;
    if (a->fatigue) eeh_rainflow_add(&a->rf, hs->moment_hinge / a->W);
    if (a->stops) {
        double f = eeh_stop_force(a->stops, hs->z_rel, hs->v_rel);
        int on = eeh_stop_contact(a->stops, hs->z_rel);
        if (on && !a->in_contact) a->impacts++;
        a->in_contact = on;
        if (fabs(f) > a->fstop) a->fstop = fabs(f);
    }
    a->n++;
    a->v2 += hs->v_rel * hs->v_rel;
    a->psum += hs->power;
    if (hs->power > a->pmax) a->pmax = hs->power;
    if (a->bridge) {
        double ps = hs->v_store * fabs(hs->current), pm = hs->u_oc * hs->u_oc / (4.0 * a->R_i);
        if (!isnan(a->tprev)) {
            a->estore += 0.5 * (ps + a->sprev) * (t - a->tprev);
            a->ematch += 0.5 * (pm + a->mprev) * (t - a->tprev);
        }
        a->sprev = ps;
        a->mprev = pm;
        a->vend = hs->v_store;
    }
    if (!isnan(a->tprev)) a->energy += 0.5 * (hs->power + a->pprev) * (t - a->tprev);
    a->tprev = t;
    a->pprev = hs->power;
    if (fabs(hs->z_rel) > a->zmax) a->zmax = fabs(hs->z_rel);
    if (fabs(hs->u_oc) > a->uoc) a->uoc = fabs(hs->u_oc);
    if (fabs(hs->u_load) > a->uload) a->uload = fabs(hs->u_load);
    if (fabs(hs->moment) > a->mmax) a->mmax = fabs(hs->moment);
}

void eeh_harv_acc_finish(eeh_harv_acc *a, const eeh_params *p, eeh_summary *s)
{
    double nn = a->n ? (double)a->n : NAN;
    s->tip_vel_rms = sqrt(a->v2 / nn);
    s->power_mean = a->psum / nn;
    s->power_load = p->R_load / (p->R_internal + p->R_load) * s->power_mean;
    s->power_peak = a->pmax;
    s->energy = a->energy;
    s->stroke = a->zmax;
    s->voltage_oc_peak = a->uoc;
    s->voltage_load_peak = a->uload;
    double EI, mu, W;
    eeh_lever_section(p, &EI, &mu, &W);
    s->stress_max = eeh_lever_has_stress(p) ? a->mmax / W : NAN; /* a section modulus W: not NAN */
    s->fatigue_damage = s->stress_range_max = NAN;
    if (a->fatigue) {
        int ok = eeh_rainflow_finish(&a->rf) == 0;
        s->fatigue_damage = ok ? a->mi.damage : NAN;
        s->stress_range_max = ok ? a->mi.range_max : NAN;
        eeh_rainflow_free(&a->rf);
        a->fatigue = 0;
    }
    if (a->bridge) s->power_load = s->voltage_load_peak = NAN; /* no load resistor */
    s->energy_stored = a->bridge ? a->estore : NAN;
    s->store_v_end = a->bridge ? a->vend : NAN;
    s->conversion_efficiency = a->bridge ? a->estore / a->ematch : NAN;
    s->stop_impacts = a->stops ? a->impacts : NAN;
    s->stop_force_max = a->stops ? a->fstop : NAN;
}

void eeh_harv_traffic(double trains_per_day, eeh_summary *s)
{
    s->damage_per_day = trains_per_day * s->fatigue_damage;
    s->energy_stored_per_day = trains_per_day * s->energy_stored;
    s->life_years = eeh_harv_life_years(s->damage_per_day);
}

void eeh_harv_node(const eeh_params *p, eeh_summary *s)
{
    s->measurements_per_day = NAN;
    if (!(p->node_measurement_energy > 0)) return;
    double day = eeh_lever_has_bridge(p) ? s->energy_stored_per_day
                                         : p->R_load / (p->R_internal + p->R_load) * s->energy_per_day;
    s->measurements_per_day = (day - 86400.0 * p->node_standby_power) / p->node_measurement_energy;
}

double eeh_harv_life_years(double damage_per_day)
{
    double life = 1.0 / (EEH_DAYS_PER_YEAR * damage_per_day);
    return isnan(life) ? NAN : fmin(life, EEH_LIFE_YEARS_MAX);
}

void eeh_harv_array(const eeh_summary *per, int n, const double *x, int with_ref, eeh_summary *s)
{
    s->n_eeh = n;
    for (int k = 0; k < n; k++) {
        s->eeh_x[k] = x[k];
        s->eeh_power_mean[k] = per[k].power_mean;
        s->eeh_energy[k] = per[k].energy;
        s->eeh_stroke[k] = per[k].stroke;
        s->eeh_tip_vel_rms[k] = per[k].tip_vel_rms;
        if (with_ref) s->eeh_ref_vel_rms[k] = per[k].ref_vel_rms;
    }
    if (n == 1) { /* bit for bit the single harvester's figures */
        s->tip_vel_rms = per[0].tip_vel_rms;
        s->power_mean = per[0].power_mean;
        s->power_load = per[0].power_load;
        s->power_peak = per[0].power_peak;
        s->energy = per[0].energy;
        s->stroke = per[0].stroke;
        s->voltage_oc_peak = per[0].voltage_oc_peak;
        s->voltage_load_peak = per[0].voltage_load_peak;
        s->stress_max = per[0].stress_max;
        s->fatigue_damage = per[0].fatigue_damage;
        s->stress_range_max = per[0].stress_range_max;
        s->stop_impacts = per[0].stop_impacts;
        s->stop_force_max = per[0].stop_force_max;
        s->energy_stored = per[0].energy_stored;
        s->store_v_end = per[0].store_v_end;
        s->conversion_efficiency = per[0].conversion_efficiency;
        if (with_ref) s->ref_vel_rms = per[0].ref_vel_rms;
        return;
    }
    double v2 = 0, r2 = 0, em = 0;
    s->power_mean = s->power_load = s->energy = 0;
    s->power_peak = s->stroke = s->voltage_oc_peak = s->voltage_load_peak = s->stress_max = -INFINITY;
    for (int k = 0; k < n; k++) {
        const eeh_summary *e = &per[k];
        v2 += e->tip_vel_rms * e->tip_vel_rms;
        r2 += e->ref_vel_rms * e->ref_vel_rms;
        s->power_mean += e->power_mean;
        s->power_load += e->power_load;
        s->energy += e->energy;
        s->power_peak = fmax(s->power_peak, e->power_peak);
        s->stroke = fmax(s->stroke, e->stroke);
        s->voltage_oc_peak = fmax(s->voltage_oc_peak, e->voltage_oc_peak);
        s->voltage_load_peak = fmax(s->voltage_load_peak, e->voltage_load_peak);
        s->stress_max = isnan(e->stress_max) ? NAN : fmax(s->stress_max, e->stress_max);
        /* the array's life is that of its most damaged lever; impacts add up */
        s->fatigue_damage = k == 0 ? e->fatigue_damage : fmax(s->fatigue_damage, e->fatigue_damage);
        s->stress_range_max = k == 0 ? e->stress_range_max : fmax(s->stress_range_max, e->stress_range_max);
        s->stop_impacts = k == 0 ? e->stop_impacts : s->stop_impacts + e->stop_impacts;
        s->stop_force_max = k == 0 ? e->stop_force_max : fmax(s->stop_force_max, e->stop_force_max);
        /* each harvester its own bridge and store: energies add, the lowest store voltage */
        s->energy_stored = k == 0 ? e->energy_stored : s->energy_stored + e->energy_stored;
        s->store_v_end = k == 0 ? e->store_v_end : fmin(s->store_v_end, e->store_v_end);
        em += e->energy_stored / e->conversion_efficiency;
    }
    s->conversion_efficiency = s->energy_stored / em;
    s->tip_vel_rms = sqrt(v2 / n);
    if (with_ref) s->ref_vel_rms = sqrt(r2 / n);
}

void eeh_harv_array_figures(const eeh_params *p, eeh_summary *s)
{
    double x[EEH_MAX_EEH];
    int n = eeh_params_eeh_offsets(p, x);
    /* a single harvester equips one bay (one per fastener, paper Sec. 5) */
    double gap = n == 1 ? p->spacing : p->eeh_positions[0] ? x[n - 1] / (n - 1) : p->eeh_pitch > 0 ? p->eeh_pitch : p->spacing;
    s->eeh_count = n;
    s->array_length = n * gap;
    s->energy_per_eeh = s->energy / n;
    s->energy_per_metre = s->energy / s->array_length;
}

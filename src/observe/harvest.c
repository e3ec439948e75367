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

void eeh_harv_acc_add(eeh_harv_acc *a, double t, const eeh_harv_sample *hs)
{
    if (t < a->t0 - 1e-12 || t > a->t1 + 1e-12) return;
    a->n++;
    a->v2 += hs->v_rel * hs->v_rel;
    a->psum += hs->power;
    if (hs->power > a->pmax) a->pmax = hs->power;
    if (!isnan(a->tprev)) a->energy += 0.5 * (hs->power + a->pprev) * (t - a->tprev);
    a->tprev = t;
    a->pprev = hs->power;
    if (fabs(hs->z_rel) > a->zmax) a->zmax = fabs(hs->z_rel);
    if (fabs(hs->u_oc) > a->uoc) a->uoc = fabs(hs->u_oc);
    if (fabs(hs->u_load) > a->uload) a->uload = fabs(hs->u_load);
    if (fabs(hs->moment) > a->mmax) a->mmax = fabs(hs->moment);
}

void eeh_harv_acc_finish(const eeh_harv_acc *a, const eeh_params *p, eeh_summary *s)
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
    s->stress_max = p->mount == EEH_MOUNT_LEVER && !isnan(W) ? a->mmax / W : NAN;
}

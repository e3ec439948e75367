/* shaker.c: the harvester alone on a shaker table (paper Sec. 3, Fig. 6-7).
 *
 * The floating magnet (mass m) on the magnetic spring (k, optional cubic
 * k3), mechanical damping c, in a tube on a table moving y = Y sin(w t).
 * With z the magnet's displacement relative to the tube (and the coil):
 *     m z'' + c z' + k z + k3 z^3 + F_em = m w^2 Y sin(w t),
 *     F_em = B l I,   L I' + (R_i + R_l) I = B l z'   (paper Eq. 7),
 * and with L = 0, F_em = C_l z' (C_l as for the harvester; with
 * harvester.Bl = 0, B l = sqrt(C_l (R_i + R_l)) gives the voltages).
 *
 * Integrator: classical RK4 with a fixed step, not the Newmark code: the
 * cubic spring is not expressible in the constant M, C, K of eeh_model (the
 * Newmark step factors one matrix and its force hook sees no state), and
 * the three-state system costs microseconds either way. Step: the smallest
 * of 1/400 of the excitation period, 1/100 of the linear natural period and
 * half the circuit time constant L/R.
 *
 * Reported (steady state = the last min(10, cycles/2) excitation cycles):
 * shaker_voltage_peak = voltage_load_peak = peak coil terminal voltage
 * R_l I, which is what the paper's oscilloscope across the coil reads (its
 * 10X probe is ~10 Mohm: set harvester.R_load to it and the reading is the
 * open-circuit voltage B l z', as problems/shaker_fig7.ini does);
 * voltage_oc_peak = peak B l z'; shaker_rel_amp = peak |z|; shaker_power =
 * mean (R_i + R_l) I^2. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "model/lever.h"
#include "sim/companion.h"

#define PI 3.14159265358979323846

typedef struct shk {
    double m, c, k, k3, w, Y, Bl, R, L, Cl;
} shk;

/* state x = (z, z', I) (I unused with L = 0) */
static void rhs(const shk *s, double t, const double x[3], double dx[3])
{
    double fem = s->L > 0 ? s->Bl * x[2] : s->Cl * x[1];
    dx[0] = x[1];
    dx[1] = (s->m * s->w * s->w * s->Y * sin(s->w * t) - s->c * x[1] - s->k * x[0] - s->k3 * x[0] * x[0] * x[0] - fem) / s->m;
    dx[2] = s->L > 0 ? (s->Bl * x[1] - s->R * x[2]) / s->L : 0.0;
}

static const char *const sh_names[] = {"t", "y_base", "z_rel", "v_rel", "I_coil", "U_oc", "U_load", "P_electric"};
static const char *const sh_units[] = {"s", "m", "m", "m/s", "A", "V", "V", "W"};

eeh_status eeh_shaker_run(const eeh_params *p, eeh_trace *tr, eeh_summary *out, eeh_error *err)
{
    shk s = {p->shaker_mass, p->shaker_c, p->shaker_k, p->shaker_k3, 2 * PI * p->shaker_frequency, p->shaker_amplitude,
             eeh_harvester_Bl(p), p->R_internal + p->R_load, p->Bl > 0 ? p->inductance : 0.0, eeh_harvester_Cl(p)};
    double T = 1.0 / p->shaker_frequency, h = T / 400.0;
    double Tn = 2 * PI * sqrt(s.m / s.k);
    if (Tn / 100.0 < h) h = Tn / 100.0;
    if (s.L > 0 && 0.5 * s.L / s.R < h) h = 0.5 * s.L / s.R;
    double t_end = p->shaker_cycles * T;
    double ss = p->shaker_cycles >= 20 ? 10.0 : 0.5 * p->shaker_cycles;
    double t_ss = t_end - ss * T;
    double nsd = ceil(t_end / h);
    if (nsd > 5e7)
        return eeh_fail(err, EEH_E_INPUT,
                        "shaker: %.3g steps needed (circuit time constant L/R = %.3g s); reduce shaker.cycles or "
                        "raise harvester.L",
                        nsd, s.L / s.R);
    size_t nsteps = (size_t)nsd;
    h = t_end / (double)nsteps;
    if (tr) {
        eeh_trace_destroy(tr);
        tr->n_channels = 8;
        for (int c = 0; c < 8; c++) {
            tr->names[c] = sh_names[c];
            tr->units[c] = sh_units[c];
        }
        tr->cap = nsteps + 1;
        tr->data = malloc(tr->cap * tr->n_channels * sizeof *tr->data);
        if (!tr->data) return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    }
    double x[3] = {0, 0, 0};
    double vmax = 0, ulmax = 0, zmax = 0, psum = 0;
    size_t np = 0;
    for (size_t i = 0; i <= nsteps; i++) {
        double t = (double)i * h;
        double I = s.L > 0 ? x[2] : s.Bl * x[1] / s.R;
        double uoc = s.Bl * x[1], ul = p->R_load * I, pw = s.R * I * I;
        if (t >= t_ss - 1e-12) {
            if (fabs(uoc) > vmax) vmax = fabs(uoc);
            if (fabs(ul) > ulmax) ulmax = fabs(ul);
            if (fabs(x[0]) > zmax) zmax = fabs(x[0]);
            psum += pw;
            np++;
        }
        if (tr) {
            double row[8] = {t, s.Y * sin(s.w * t), x[0], x[1], I, uoc, ul, pw};
            memcpy(tr->data + tr->n_samples * 8, row, sizeof row);
            tr->n_samples++;
        }
        if (i == nsteps) break;
        double k1[3], k2[3], k3[3], k4[3], y[3];
        rhs(&s, t, x, k1);
        for (int j = 0; j < 3; j++) y[j] = x[j] + 0.5 * h * k1[j];
        rhs(&s, t + 0.5 * h, y, k2);
        for (int j = 0; j < 3; j++) y[j] = x[j] + 0.5 * h * k2[j];
        rhs(&s, t + 0.5 * h, y, k3);
        for (int j = 0; j < 3; j++) y[j] = x[j] + h * k3[j];
        rhs(&s, t + h, y, k4);
        for (int j = 0; j < 3; j++) x[j] += h / 6.0 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
        if (!(fabs(x[0]) < 10.0) || !isfinite(x[1]) || !isfinite(x[2]))
            return eeh_fail(err, EEH_E_DIVERGED, "shaker: magnet motion diverged at t = %.6g s", t);
    }
    out->shaker_voltage_peak = ulmax;
    out->voltage_load_peak = ulmax;
    out->voltage_oc_peak = vmax;
    out->shaker_rel_amp = zmax;
    out->shaker_power = np ? psum / (double)np : NAN;
    out->steps = (double)nsteps;
    return EEH_OK;
}

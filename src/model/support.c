/* support.c: see support.h. */
#include "model/support.h"

#include <complex.h>

#include "model/model.h"

void eeh_support_get(const eeh_params *p, eeh_support *s)
{
    int L = p->layers < 1 ? 1 : p->layers > EEH_SUPPORT_LAYERS ? EEH_SUPPORT_LAYERS : p->layers;
    s->layers = L;
    s->n_mass = L - 1;
    const double mass[EEH_SUPPORT_LAYERS - 1] = {p->mass1, p->mass2};
    const double k[EEH_SUPPORT_LAYERS] = {p->pad_k, p->k2, p->k3}, c[EEH_SUPPORT_LAYERS] = {p->pad_c, p->c2, p->c3};
    for (int l = 0; l < EEH_SUPPORT_LAYERS; l++) {
        if (l < EEH_SUPPORT_LAYERS - 1) s->mass[l] = mass[l];
        s->k[l] = k[l];
        s->c[l] = c[l];
    }
}

void eeh_support_stamp(const eeh_support *s, const eeh_seat *seat, eeh_asm *a)
{
    for (int l = 0; l < s->layers; l++) {
        size_t top = l == 0 ? seat->rail_dof : seat->mass_dof[l - 1];
        size_t below = l < s->n_mass ? seat->mass_dof[l] : EEH_NONE;
        if (l > 0) eeh_asm_mass(a, top, s->mass[l - 1]);
        eeh_asm_spring(a, top, below, s->k[l], s->c[l]);
    }
}

size_t eeh_support_base_dof(const eeh_support *s, const eeh_seat *seat)
{
    return s->n_mass > 0 ? seat->mass_dof[0] : EEH_NONE;
}

static double rel(const double *x, size_t a, size_t b) { return x[a] - (b == EEH_NONE ? 0.0 : x[b]); }

double eeh_support_pad_force(const eeh_support *s, const eeh_seat *seat, const double *q, const double *v)
{
    size_t below = eeh_support_base_dof(s, seat);
    return s->k[0] * rel(q, seat->rail_dof, below) + s->c[0] * rel(v, seat->rail_dof, below);
}

double eeh_support_flexibility(const eeh_support *s)
{
    double f = 1.0 / s->k[0];
    for (int l = 1; l < s->layers; l++) f += 1.0 / s->k[l];
    return f;
}

int eeh_support_chain(const eeh_support *s, double rail_mass, double *mass, double *k)
{
    mass[0] = rail_mass;
    for (int l = 0; l < s->layers; l++) {
        if (l > 0) mass[l] = s->mass[l - 1];
        k[l] = s->k[l];
    }
    return s->layers;
}

double complex eeh_support_dynamic_stiffness(const eeh_support *s, double w)
{
    int L = s->layers;
    double complex K = s->k[L - 1] + I * w * s->c[L - 1]; /* the last spring, to ground */
    for (int l = L - 2; l >= 0; l--) {
        double complex below = K - s->mass[l] * w * w, sp = s->k[l] + I * w * s->c[l];
        K = sp * below / (sp + below); /* spring l in series with mass l on what is below it */
    }
    return K;
}

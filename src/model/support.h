/* support.h: the support-layer chain under every rail seat (internal), in
 * one place for the assembly, `eeh modes`, the one-way error estimate and
 * whoever attaches to a seat.
 *
 * Top down (docs/model.md, "Track"): the rail pad (track.pad_k, pad_c)
 * onto the first support mass (track.mass1: the slab share of CRTS II, the
 * sleeper of a ballasted track), layer 2 (k2, c2) onto the second mass
 * (mass2: the ballast), layer 3 (k3, c3) onto rigid ground; cut at
 * track.layers springs, the last one to ground. A seat's masses are its DOFs
 * after its rail node's (w, theta). The BASE of a seat is where an
 * attachment's fixed part (the lever's hinge, the coil) sits: the first
 * support mass, or rigid ground with track.layers = 1. */
#ifndef EEH_MODEL_SUPPORT_H
#define EEH_MODEL_SUPPORT_H

#include <stddef.h>

#include "eeh/params.h"
#include "model/assembler.h"

#define EEH_SUPPORT_LAYERS 3 /* most springs in a chain (track.layers maximum) */

typedef struct eeh_support {
    int layers;                                /* springs in the chain, 1..EEH_SUPPORT_LAYERS */
    int n_mass;                                /* masses per seat: layers - 1 */
    double mass[EEH_SUPPORT_LAYERS - 1];       /* kg per rail seat, top down */
    double k[EEH_SUPPORT_LAYERS];              /* N/m: pad, layer 2, layer 3 */
    double c[EEH_SUPPORT_LAYERS];              /* N s/m, same order */
} eeh_support;

/* One rail seat of a model. */
typedef struct eeh_seat {
    size_t node;                               /* rail node at the seat */
    size_t rail_dof;                           /* its w DOF */
    size_t mass_dof[EEH_SUPPORT_LAYERS - 1];   /* the seat's masses, EEH_NONE beyond n_mass */
} eeh_seat;

/* The chain track.* describes. */
void eeh_support_get(const eeh_params *p, eeh_support *s);
/* Stamp one seat's chain (pads, masses, layers). */
void eeh_support_stamp(const eeh_support *s, const eeh_seat *seat, eeh_asm *a);
/* DOF of the seat's base (first support mass), EEH_NONE = rigid ground. */
size_t eeh_support_base_dof(const eeh_support *s, const eeh_seat *seat);
/* Force in the seat's pad (N, positive in compression) at state q, v. */
double eeh_support_pad_force(const eeh_support *s, const eeh_seat *seat, const double *q, const double *v);
/* Series flexibility of the chain (m/N): 1/k_pad + 1/k_2 + ... */
double eeh_support_flexibility(const eeh_support *s);
/* Dynamic stiffness of the chain seen from the rail at angular frequency
 * w (rad/s), N/m per rail seat: springs k_l + i w c_l, masses -w^2 m_l,
 * combined from the ground up (the pad in series with the first mass on
 * the layers below it). w = 0: the series static stiffness. (_Complex:
 * no <complex.h> here, whose macro I would reach every includer.) */
double _Complex eeh_support_dynamic_stiffness(const eeh_support *s, double w);
/* The chain of one seat with the rail's share rail_mass (kg) on top, as
 * masses mass[0..n-1] (rail first) and springs k[0..n-1] (k[i] under
 * mass i, the last to ground): n = layers. */
int eeh_support_chain(const eeh_support *s, double rail_mass, double *mass, double *k);

#endif

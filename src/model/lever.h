/* lever.h: the EEH as attachments (model/attach.h) of the assembled system
 * (internal): eeh_lever_ops (the elastic lever with the harvester at its far
 * end) and eeh_rail_harvester_ops (the harvester directly on the rail).
 *
 * Lever layout (model-notes.md, "Lever"): x from the near end (rail, x = 0)
 * to the far end (x = L = l_b + l_a), hinge at x = l_b on the base of the
 * nearest support seat (model/support.h: the slab share; rigid ground with
 * track.layers = 1). Nodes i = 0..N (N = lever.elements), n_b of the
 * elements on the near arm (in proportion to length, at least 2), node n_b
 * exactly at the hinge. DOFs (own DOFs numbered from at->first_dof in this
 * order):
 *   node 0:    w = the rail DOF at the attachment (at->rail_dof; rigid
 *              connection) or an own DOF joined to it by lever.k_connection;
 *              theta own;
 *   node n_b:  w = at->base_dof (the seat's base) or none (ground); theta own;
 *   others:    w, theta own;
 *   last:      the circuit charge (harvester.Bl > 0 and harvester.L > 0).
 * The harvester acts between the far-end w (at->tip_dof) and the coil on the
 * base (at->base_dof); on the rail, between the rail and the base. */
#ifndef EEH_MODEL_LEVER_H
#define EEH_MODEL_LEVER_H

#include <stddef.h>
#include "eeh/modes.h"
#include "eeh/params.h"
#include "eeh/status.h"
#include "model/attach.h"

struct eeh_model;

/* The two kinds (model/attach.h; eeh.mount = lever, rail: the table in
 * attach.c names them). */
extern const eeh_attach_ops eeh_lever_ops, eeh_rail_harvester_ops;

/* C_l in use: given directly, or (B l)^2 / (R_i + R_l). */
double eeh_harvester_Cl(const eeh_params *p);
/* B l in use: given, or implied by a directly given C_l and the circuit,
 * sqrt(C_l (R_i + R_l)) (so voltages and currents are defined either way). */
double eeh_harvester_Bl(const eeh_params *p);

/* Section properties: EI (N m^2), mass per metre (kg/m), section modulus
 * I/c (m^3): b h^2 / 6 of the section form, lever.section_modulus of the
 * EI form, NAN when neither gives it. */
void eeh_lever_section(const eeh_params *p, double *EI, double *mu, double *W);
/* The features of p's EEH (eeh_attach_features; 0 for the rail harvester
 * and without an EEH), one by one. 1 when the lever's bending stress is
 * defined (a lever with a section modulus): the moment channels are then
 * recorded. */
int eeh_lever_has_stress(const eeh_params *p);
/* 1 when the lever EEH's coil feeds a diode bridge (harvester.circuit =
 * bridge, eeh.mount = lever, with B l > 0 and L > 0: the current is a
 * state); the PAF reference on the rail stays resistive. */
int eeh_lever_has_bridge(const eeh_params *p);
/* 1 when the EEH of p is a linear time-invariant system (no end stops on
 * a lever, no diode bridge; the rail-mounted PAF reference never has them):
 * the condition for a frequency-domain one-way path; a nonlinear device
 * (harvester.stroke_limit > 0) needs the time-stepping lever run. */
int eeh_lever_is_linear(const eeh_params *p);

/* Lever natural frequencies (Hz, ascending) with the rail DOF and the hinge
 * held, far end free (tip mass included, no harvester damping). Fills
 * f[0..nf-1] (NAN beyond the model's DOF count). */
eeh_status eeh_lever_freqs(const eeh_params *p, double *f, int nf, eeh_error *err);
/* The first lever mode, undamped and damped (eeh_lever_mode in eeh/modes.h). */
eeh_status eeh_lever_mode1(const eeh_params *p, eeh_lever_mode *lm, eeh_error *err);

/* The lever alone as an eeh_model: DOF 0 = the rail at the near end, DOF 1 =
 * the slab at the hinge (and coil), lever DOFs from 2 (same layout and same
 * elements as in the coupled system): one attachment, m->att[0]. No
 * vehicle, no rail nodes beyond the one. M, C, K hold the full lever
 * matrices including the rows of DOFs 0 and 1 (the forces the lever exerts
 * on rail and slab). */
eeh_status eeh_lever_model_create(const eeh_params *p, struct eeh_model **out, eeh_error *err);

/* End stops (harvester.stroke_limit = g > 0, stop_k = k, stop_c = c): the
 * force on the far end (positive = +z, downward) at far-end displacement z
 * and velocity v relative to the coil: -(k (z - g) + c v) for z > g,
 * -(k (z + g) + c v) for z < -g, 0 between, and never pulling the far end
 * into the stop (clipped at 0). eeh_stop_contact: 1 when |z| > g. Both 0
 * without stops (also eeh.mount = rail: the PAF reference has none). */
double eeh_stop_force(const eeh_params *p, double z, double v);
int eeh_stop_contact(const eeh_params *p, double z);

/* Harvester state at one instant. */
typedef struct eeh_harv_sample {
    double z_rel;      /* m, far end (magnet) displacement relative to the coil */
    double v_rel;      /* m/s, its velocity */
    double current;    /* A, coil current */
    double force;      /* N, transducer force on the far end (positive = downward) */
    double power;      /* W, electrical power: (R_i + R_l) I^2 (= C_l v^2 with L = 0); bridge: the EMF's power B l v_rel I */
    double u_oc;       /* V, open-circuit voltage B l v_rel */
    double u_load;     /* V, load voltage R_l I (NAN with the bridge) */
    double moment;     /* N m, max |bending moment| along the lever (with a section modulus, else NAN) */
    double moment_hinge; /* N m, signed bending moment EI w'' at the hinge (with a section modulus, else NAN) */
    double v_store;    /* V, storage voltage behind the bridge (set by the caller from the integrator; NAN without) */
} eeh_harv_sample;

/* Evaluate the harvester channels of attachment at from a model state. */
void eeh_harvester_sample(const struct eeh_model *m, const eeh_attachment *at, const double *q, const double *v,
                          eeh_harv_sample *hs);

#endif

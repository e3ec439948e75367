/* attach.h: attachments to the track, as ONE interface (internal).
 *
 * An attachment is anything fixed to the rail at a point and, through its
 * base, to the support seat nearest to that point: the EEH (the elastic
 * lever with its harvester, model/lever.c; or the harvester directly on the
 * rail, the PAF reference), later a sensor mass or a rail damper. The model
 * keeps a list of them (m->att, m->n_att); building a model
 *   1. lists the attachments the parameters ask for (eeh_attach_list),
 *   2. meshes the rail with a node at each one's position x,
 *   3. numbers each one's own DOFs (ops->ndof) right after its rail node
 *      and that node's support masses, in list order, so the skyline
 *      profile stays short,
 *   4. places each (ops->place: rail, base and own DOFs known; set the
 *      kind's outputs, e.g. the harvester's far-end DOF), and
 *   5. stamps each into M, C, K, f0 (ops->stamp, in both assembly passes,
 *      model/assembler.h) after the rail and the supports, before the
 *      vehicle.
 * A harvesting kind (sample set) also tells the run plan, the modes report,
 * the evaluation and the one-way path what they need of it: its progress
 * name, its PAF reference kind (the companion run), its device features
 * (stress, stops, bridge), its own modes, its rigid PAF and its model alone
 * (the one-way path). Nobody else asks eeh.mount: the key's value maps to a
 * kind in ONE place, the table in attach.c (eeh_attach_kind), and callers
 * dispatch through the ops.
 *
 * A new kind: a file with its eeh_attach_ops (like lever.c) and its row in
 * the table of attach.c (with its eeh.mount value in the parameter
 * registry). More of them (an array of EEHs) are more entries of the list. */
#ifndef EEH_MODEL_ATTACH_H
#define EEH_MODEL_ATTACH_H

#include <stddef.h>

#include "eeh/modes.h"
#include "eeh/params.h"
#include "eeh/status.h"
#include "model/assembler.h"

struct eeh_model;
struct eeh_attachment;
struct eeh_harv_sample;

/* Device features of a harvesting kind at p (eeh_attach_ops.features) */
enum {
    EEH_ATT_STRESS = 1, /* a bending stress: the moment channels are recorded (a section modulus) */
    EEH_ATT_STOPS = 2,  /* end stops (harvester.stroke_limit > 0): nonlinear, integrator newmark */
    EEH_ATT_BRIDGE = 4  /* a diode bridge behind the coil (harvester.circuit = bridge, B l > 0, L > 0) */
};

/* A kind's own modes (the attachment alone, rail and base held): the modes
 * report's entries "LABEL 1..3", the dt resolution of the run plan and the
 * summary's lever_f1 / lever_zeta / lever_modal_mass / band_share. */
typedef struct eeh_attach_modes {
    const char *label; /* "lever mode": the modes report's entries are "lever mode 1" ... */
    const char *note;  /* how they are computed, for the report */
    /* natural frequencies, Hz ascending, f[0..nf-1] (NAN beyond its DOFs) */
    eeh_status (*freqs)(const eeh_params *p, double *f, int nf, eeh_error *err);
    /* the first damped mode, with the harvester */
    eeh_status (*mode1)(const eeh_params *p, eeh_lever_mode *lm, eeh_error *err);
} eeh_attach_modes;

typedef struct eeh_attach_ops {
    const char *kind;  /* for messages: "lever EEH", "rail harvester" */
    /* own DOFs the attachment adds (0 allowed) */
    size_t (*ndof)(const eeh_params *p);
    /* once numbered (x, node, seat, rail_dof, base_dof, first_dof set): the
     * kind's derived values (tip_dof, charge_dof, Cl, eta); may fail */
    eeh_status (*place)(struct eeh_attachment *at, const struct eeh_model *m, eeh_error *err);
    /* its terms, in the pattern and in the value pass */
    void (*stamp)(const struct eeh_attachment *at, const struct eeh_model *m, eeh_asm *a);
    /* harvester channels at state q, v (NULL: the kind harvests nothing) */
    void (*sample)(const struct eeh_attachment *at, const struct eeh_model *m, const double *q, const double *v,
                   struct eeh_harv_sample *hs);
    /* ---- what the run plan, the modes report, the evaluation and the
     * one-way path ask of a harvesting kind (all NULL / 0 for others) ---- */
    const char *run_name; /* the design's own run in progress reports: "lever run" */
    /* the kind whose run, everything else equal, is this one's PAF
     * reference (paper Eq. 18: paf = (v_tip rms / its v_tip rms)^2; a third
     * run of the evaluation, a shareable companion); NULL: the kind is its
     * own reference (paf = 1 by definition, and its run records the
     * reference's rail-velocity spectrum, ref_vel_cdf) */
    const struct eeh_attach_ops *reference;
    /* EEH_ATT_* features at p (NULL: none) */
    unsigned (*features)(const eeh_params *p);
    /* its own modes (NULL: none) */
    const eeh_attach_modes *modes;
    /* rigid PAF, 1: the amplification of the kind made rigid (lever:
     * r_l^2; summary paf_rigid; NULL: NAN, and 1 for its own reference) */
    double (*paf_rigid)(const eeh_params *p);
    /* the attachment alone as a model (eeh_lever_model_create's layout: DOF
     * 0 the rail, 1 the base, own DOFs from 2; m->att[0]), for the one-way
     * path (sim/oneway.c; eeh.coupling = one_way); NULL: the kind has no
     * one-way path and is always evaluated two-way */
    eeh_status (*alone)(const eeh_params *p, struct eeh_model **out, eeh_error *err);
} eeh_attach_ops;

typedef struct eeh_attachment {
    const eeh_attach_ops *ops;
    double x;          /* m, track position (a rail node is put there) */
    /* numbering (model build) */
    size_t node;       /* rail node at x */
    size_t seat;       /* index of the support seat nearest to x (m->seat), or EEH_NONE */
    size_t rail_dof;   /* w DOF of the rail at x */
    size_t base_dof;   /* DOF the fixed part (hinge, coil) sits on: the seat's base (support.h), EEH_NONE = ground */
    size_t first_dof;  /* first own DOF (ndof of them), EEH_NONE without */
    size_t ndof;
    /* set by place: the harvester */
    size_t tip_dof;    /* DOF the magnet moves with (lever far end; the rail for a rail harvester) */
    size_t charge_dof; /* circuit charge (harvester.L > 0, row sign flipped), else EEH_NONE */
    double Cl;         /* N s/m, harvester damping in use */
    double eta;        /* s, structural damping C = eta K of a lever (0 without) */
} eeh_attachment;

/* The attachments p asks for, allocated into *at (*n of them; the caller
 * frees *at; NULL when none): eeh.mount = lever or rail puts one EEH at the
 * observation point (observe.offset), or an array of them there and at
 * eeh.pitch / eeh.positions past it (eeh_params_eeh_offsets), all alike.
 * Only ops and x are set. */
eeh_status eeh_attach_list(const eeh_params *p, eeh_attachment **at, size_t *n, eeh_error *err);

/* The first attachment that harvests, or NULL. */
const eeh_attachment *eeh_model_harvester(const struct eeh_model *m);

/* The kind eeh.mount of p names, NULL for none (whatever run.kind): the
 * one reading of eeh.mount's value (attach.c). */
const eeh_attach_ops *eeh_attach_kind(const eeh_params *p);
/* p->mount (eeh.mount) = the value naming kind (NULL: none): a companion
 * run's or a kind's own model's parameters. */
void eeh_attach_set_kind(eeh_params *p, const eeh_attach_ops *kind);
/* DOFs one EEH of p adds (0 without one or off the track). */
size_t eeh_attach_ndof(const eeh_params *p);
/* EEH_ATT_* features of p's EEH (0 without one). */
unsigned eeh_attach_features(const eeh_params *p);
/* 1 when an evaluation of p takes the one-way path: a track run, a kind
 * with a model alone, eeh.coupling = one_way (the no-EEH run drives it). */
int eeh_attach_oneway(const eeh_params *p);
/* Runs of one evaluation of p (eeh_run_plan.runs): the design's own (or
 * the one-way lever runs), the no-EEH companion and the PAF reference;
 * *full: the runs of the whole coupled system among them (the one-way
 * path's lever runs are not). */
int eeh_attach_runs(const eeh_params *p, int *full);
/* The one-way path's model alone of p's kind (eeh_attach_ops.alone). */
eeh_status eeh_attach_alone(const eeh_params *p, struct eeh_model **out, eeh_error *err);

#endif

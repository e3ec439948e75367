/* model.h: the assembled second-order system of one run (internal).
 *
 *     M q'' + C q' + K q = f0 + sum_i u_i P_i + f_ext(t)
 *
 * q holds rail nodes (w, theta), support masses, the attachments' DOFs (the
 * EEH: lever nodes, harvester) and the vehicle, ordered along the track so
 * that M, C, K share a short skyline profile (model/mesh.h). The vehicle
 * block is last and couples to the track only through the moving
 * wheel-rail contacts P_i, which the integrators treat through the contact
 * flexibility (model/contact.h). Displacements are positive downward.
 * Who owns what: docs/model.md, "The model layer". */
#ifndef EEH_MODEL_MODEL_H
#define EEH_MODEL_MODEL_H

#include <stddef.h>

#include "eeh/irregularity.h"
#include "eeh/params.h"
#include "eeh/sim.h"
#include "eeh/status.h"
#include "linalg/skyline.h"
#include "model/attach.h"
#include "model/contact.h"
#include "model/support.h"

#define EEH_NONE ((size_t)-1)

/* A place of an array's harvester (eeh.count, eeh.positions): where it is
 * and what it is fixed to. */
typedef struct eeh_place {
    double x;              /* m, track position (obs_x + its offset) */
    size_t node;           /* rail node at x */
    size_t seat;           /* the seat nearest to x (a tie mid-bay: the earlier), EEH_NONE without seats */
    size_t rail_dof;       /* w DOF of the rail at x */
    size_t base_dof;       /* the seat's base (hinge and coil), EEH_NONE = ground */
} eeh_place;

typedef struct eeh_model {
    eeh_params p;          /* copy of the parameters the model was built from */
    size_t n;              /* number of DOFs */
    eeh_profile prof;      /* shared skyline profile of M, C, K */
    double *M, *C, *K;     /* kg, N s/m, N/m (generalised) on prof */
    double *f0;            /* N, constant load vector (vehicle weight, static loads) */

    /* rail mesh (model/mesh.c) */
    size_t n_nodes;
    double *node_x;        /* m, node positions (observation point at x = obs_x) */
    size_t *node_dof;      /* DOF of w at each node; theta is node_dof + 1 */
    double obs_x;          /* m */
    size_t obs_node;

    /* supports (model/support.h) */
    eeh_support support;   /* the layer chain of every seat */
    size_t n_seats;
    eeh_seat *seat;        /* n_seats, along the track */
    size_t obs_seat;       /* the seat nearest to the observation point, EEH_NONE without */

    /* attachments (model/attach.h): the EEH, or an array of them (att[k] at
     * place[k]), in numbering order */
    size_t n_att;
    eeh_attachment *att;
    /* the array's places, also without an EEH mounted (the run without EEHs
     * records the rail and the base there: each harvester's one-way drive);
     * place[0] is the observation point (n_place = 1 without an array) */
    int n_place;
    eeh_place place[EEH_MAX_EEH];

    /* motion */
    double speed;          /* m/s */
    double x_front0;       /* m, front wheel position at t = 0 */
    double t_end;          /* s */
    double t_win0, t_win1; /* s, evaluation window */

    /* contact */
    int n_wheels;
    eeh_wheel *wheel;      /* n_wheels, front first (model/contact.c) */
    int law;               /* eeh_contact_law */
    double kh;             /* N/m, linear contact stiffness */
    double G;              /* m/N^(2/3), Hertz constant */
    double P0;             /* N, static wheel load */
    eeh_irreg *irr;

    /* vehicle (model/vehicle.h) */
    size_t vstart;         /* first vehicle DOF (n without a vehicle block) */
    size_t body_dof;       /* car body bounce DOF, EEH_NONE without a car */

    /* optional prescribed forcing added to the right-hand side (one-way
     * drive of a lever-only model); NULL when unused */
    void (*force)(const void *ctx, double t, double *f_add);
    const void *force_ctx;
    /* optional prescribed motion (m, m/s) of the coil at time t, for the
     * end stops of a model whose base DOF is prescribed (the one-way lever
     * run: DOF 1 held at 0 in the integrator); ctx = force_ctx. NULL: the
     * coil moves with the attachment's base_dof */
    void (*coil_motion)(const void *ctx, double t, double *z, double *v);
    /* optional caller's buffer (EEH_MAX_EEH entries, NULL = none): Newmark
     * writes the storage voltage (V) behind the diode bridge of lever EEH k
     * (harvester.circuit = bridge) into store_v[k] before each sample, for
     * the observer */
    double *store_v;
} eeh_model;

eeh_status eeh_model_create(const eeh_params *p, eeh_model **out, eeh_error *err);
/* The same with n_extra more attachments (their ops and x) after the ones p
 * asks for (model/attach.h). */
eeh_status eeh_model_create_with(const eeh_params *p, const eeh_attachment *extra, size_t n_extra, eeh_model **out,
                                 eeh_error *err);

/* n = ceil(t_end / dt) output steps; -1 (n untouched) when that is not a
 * finite count within EEH_MAX_STEPS (eeh/sim.h), so no caller converts an
 * out-of-range double to size_t. */
int eeh_step_count(double t_end, double dt, size_t *n);
void eeh_model_destroy(eeh_model *m);

/* Rail displacement-like interpolation at the observation point. */
static inline double eeh_model_obs(const eeh_model *m, const double *q) { return q[m->node_dof[m->obs_node]]; }

/* Static equilibrium at t = 0 (vehicle weight on the irregular track), or
 * with the wheels where they are at time t. */
eeh_status eeh_model_static(const eeh_model *m, double *q, double *P, eeh_error *err);
eeh_status eeh_model_static_at(const eeh_model *m, double t, double *q, double *P, eeh_error *err);
/* Start state of a run: q0 the static equilibrium, v0 its velocity when
 * carried along at the vehicle speed (static.c explains why). */
eeh_status eeh_model_start(const eeh_model *m, double *q0, double *v0, double *P0, eeh_error *err);

/* DOF of the base (slab share) of the seat nearest to the observation
 * point: what a lever's hinge and coil sit on there; EEH_NONE = ground. */
size_t eeh_model_obs_base(const eeh_model *m);

#endif

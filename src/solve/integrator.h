/* integrator.h: the two time integrators behind one interface (internal).
 * Both consume the same eeh_model and report every output sample to an
 * observer, so one can check the other. */
#ifndef EEH_SOLVE_INTEGRATOR_H
#define EEH_SOLVE_INTEGRATOR_H

#include <stddef.h>

#include "model/model.h"

typedef struct eeh_observer {
    void *ctx;
    /* one output sample at time t: displacements, velocities, accelerations,
     * contact forces and geometry; return non-zero to stop the run */
    int (*sample)(void *ctx, double t, const double *q, const double *v, const double *a, const double *P,
                  const eeh_cgeom *g);
} eeh_observer;

/* Newmark-beta from (q0, v0) (v0 NULL = at rest) with a0 = 0: the start of
 * eeh_model_start is the static field carried along, whose acceleration
 * V^2 q_s'' is negligible; P0: contact forces at q0. */
eeh_status eeh_newmark_run(const eeh_model *m, const double *q0, const double *v0, const double *P0,
                           const eeh_observer *obs, size_t *steps, eeh_error *err);
/* SUNDIALS CVODE (BDF, Newton with the exact solve of its Newton matrix:
 * the linear part plus the contact tangents), output every dt. */
eeh_status eeh_cvode_run(const eeh_model *m, const double *q0, const double *v0, const double *P0,
                         const eeh_observer *obs, size_t *steps, eeh_error *err);

/* Shared: largest natural frequency estimate (rad/s) of K x = w^2 M x by
 * power iteration, for the conditional-stability check. */
double eeh_model_omega_max(const eeh_model *m);
/* Shared: divergence guard on a state vector. */
int eeh_state_bad(const double *q, size_t n);

#endif

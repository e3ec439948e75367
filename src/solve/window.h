/* window.h: the sliding rail (internal): the DOFs a Newmark step carries.
 *
 * The rail is meshed from the start to the end of the travel (model/
 * assemble.c), but at any instant only the bays near the wheels and near
 * the observation point move: far ahead of the train the rail is at rest,
 * far behind it the waves the wheels left have decayed in the pads. With
 * track.rail = sliding (or auto on a long run) the step carries only the DOFs of
 *     the bays from the wake length behind the last wheel to the front
 *     length ahead of the first (below; the train range, snapped
 *     outwards to rail seats, moved EEH_WINDOW_STRIDE bays at a time),
 *     the bays within track.end_margin of the observation point and of
 *     every harvester of an array (with the EEHs' DOFs and supports)
 *     while the evaluation window is open
 *     (t <= t_win1: after it nothing is measured there), and the vehicle;
 * the rail is clamped (q = v = a = 0) at the first node outside each range,
 * as the full rail's length is cut at end_margin beyond the extreme wheel
 * positions. A DOF leaves the window at rest value 0 and enters it at rest,
 * so the cost of a step is set by the window, not by the travel: linear in
 * the duration. The system of the window is the principal submatrix of the
 * model's M, C, K on its DOFs, in their order (a skyline profile of its
 * own), rebuilt when the train range moves. */
#ifndef EEH_SOLVE_WINDOW_H
#define EEH_SOLVE_WINDOW_H

#include <stddef.h>

#include "model/model.h"

/* The rail carried behind the last wheel (wake) and ahead of the first
 * (front) follows from how fast the track's free bending waves decay in the
 * train's frame (docs/model.md, "Sliding rail"). A DOF leaving the window
 * is set to rest; what still rings there is cut off, and the cut radiates
 * back to the wheels and the observation point. Per frequency f of the band
 * (0, f_max], f_max = min(1/(EEH_STEPS_PER_PERIOD dt), pinned-pinned frequency), the damped
 * Winkler beam on the support chain's dynamic stiffness K(w) per seat s,
 *     EI kappa^4 = m w^2 - K(w) / s,
 * gives the slowest free wave's decay rate Delta = |Im kappa| (1/m, the
 * root with the smallest |imaginary part|) and its group velocity
 * c_g = dw / d Re kappa. A wave left behind a train at speed v is L behind
 * it after L / (v + c_g) s, in which it ran L c_g / (v + c_g) along the rail:
 * its amplitude has fallen by exp(-mu_wake L), mu_wake = Delta c_g / (v +
 * c_g); a wave outrunning the train (c_g > v) by exp(-mu_front L), mu_front =
 * Delta c_g / (c_g - v) (Delta where c_g <= v). The lengths are where the
 * slowest of the band has fallen to EEH_WINDOW_TAIL:
 *     L = ln(1 / EEH_WINDOW_TAIL) / min_f mu,
 * at least track.end_margin. Default slab track at 300 km/h: wake 20.9 m,
 * front 19.0 m; ballasted (bench/ttb2d_case.ini): wake 34.7 m (the
 * track's resonance on the ballast at ~58 Hz, whose waves run at ~100 m/s),
 * front 13.2 m. Source: the free waves of a beam on a damped continuous
 * foundation (Grassie, Gregory, Harrison & Johnson, J. Mech. Eng. Sci. 24
 * (1982) 77-90; Thompson, Railway Noise and Vibration, Elsevier 2009,
 * ch. 3), a model of the discretely supported rail below its pinned-pinned
 * frequency; the train's frame is ours (docs/model.md). */
#define EEH_WINDOW_TAIL 5e-3
/* Bays the train range moves at once: each move re-factors the window's
 * system and re-solves the wheels' cached columns, so moving 4 bays (2.4 m)
 * at a time for ~2.4 m more rail cut the 8x-duration run's CPU from 8.7x
 * to 8.0x the 1x run's (bench/bench_duration.c; both ends move together
 * as the range's length is fixed: before, each end moved on its own, twice
 * a bay). */
#define EEH_WINDOW_STRIDE 4
/* How much shorter than the full rail the window must be for track.rail =
 * auto to choose it: each bay the window moves re-factors its system and
 * refills the column cache: a metre of window cost ~15 % more than a metre
 * of full rail (bench/bench_duration.c, before the storage reuse). */
#define EEH_WINDOW_AUTO 0.8

typedef struct eeh_window {
    const eeh_model *m;
    size_t vstart;          /* first vehicle DOF (m->n without one) */
    double wake, front;     /* m, rail carried behind the last wheel and ahead of the first */
    double x_lo, x_hi;      /* m, the train range in use (rail seat positions) */
    int obs;                /* whether the observation range is in (-1: not yet built) */
    size_t na;              /* DOFs in the window */
    size_t *dof;            /* na: model DOF of window DOF k, increasing */
    long *map;              /* m->n: window index of a model DOF, -1 outside */
    eeh_profile prof;       /* the window's system: */
    double *M, *C, *K, *f0; /* kg, N s/m, N/m, N on prof / na (f0: m->n allocated) */
    size_t cap;             /* entries allocated in M, C, K */
    size_t *first;          /* m->n: scratch, the profile's first rows */
} eeh_window;

/* The wake and front lengths (m, before the end_margin minimum) of the
 * model's track at speed v (m/s) and time step dt (s), by the formula above;
 * INFINITY on an undamped track. */
void eeh_window_lengths(const eeh_params *p, double v, double *wake, double *front);
/* Whether the model steps on a sliding window: a moving vehicle on the
 * rail, no prescribed forcing (the one-way lever run), and track.rail =
 * sliding, or auto with the train range (train + wake + front) at most
 * EEH_WINDOW_AUTO of the full rail's length. */
int eeh_window_applies(const eeh_model *m);
/* 0 or -1 (out of memory). The window is empty until the first update. */
int eeh_window_init(eeh_window *w, const eeh_model *m);
void eeh_window_free(eeh_window *w);
/* The window at time t: rebuilt (and *changed = 1) when its train range
 * differs from the one in use, or the observation range leaves it (at the
 * first step after t_win1). 0 or -1 (out of memory). */
int eeh_window_update(eeh_window *w, double t, int *changed);

#endif

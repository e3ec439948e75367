/* eeh/modes.h: natural frequencies of the problem's structures, for
 * `eeh modes` (why a design resonates): the vehicle's, the track's
 * characteristic ones, the excitation frequencies at the problem's speed and
 * the lever's. */
#ifndef EEH_MODES_H
#define EEH_MODES_H

#include <stddef.h>
#include "eeh/params.h"
#include "eeh/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* First nf natural frequencies (Hz, ascending) of the problem's lever with
 * the near end held by the rail (pinned: translation fixed, rotation free),
 * the hinge pinned and the far end free, carrying lever.tip_mass; undamped,
 * without the harvester. Same finite elements as the coupled model
 * (lever.elements); f[i] = NAN beyond the model's DOF count. */
eeh_status eeh_lever_modes(const eeh_params *p, double f[], int nf, eeh_error *err);

/* The first lever mode with its harvester (docs/eeh-coupling.md, "The
 * damped lever mode"): the same lever as eeh_lever_modes, rail and slab
 * held. */
typedef struct eeh_lever_mode {
    double f1;         /* Hz, first undamped natural frequency (eeh_lever_modes f[0]) */
    double modal_mass; /* kg, its modal mass referred to the far end: 1 / phi_tip^2 with the
                        * mode mass-normalised (phi^T M phi = 1), so f1 = sqrt(k / m) / 2 pi
                        * with k the modal stiffness m (2 pi f1)^2 at the far end */
    double fn;         /* Hz, |lambda| / 2 pi of the first damped mode of the lever with the
                        * harvester (C_l or the circuit) and the loss factor: the eigenvalue of
                        * lambda^2 M + lambda C + K continued from the first undamped mode
                        * (Rayleigh-functional iteration from i 2 pi f1); where that is not an
                        * oscillating pair (Im lambda > 0), the oscillating eigenvalue of least
                        * |lambda| of the state matrix */
    double zeta;       /* 1, its damping ratio -Re lambda / |lambda|; about
                        * C_l / (2 modal_mass 2 pi f1) + lever.loss_factor / 2 while that is
                        * well below 1 (above, the far end is held by the damper and the first
                        * oscillating mode is that held lever's) */
} eeh_lever_mode;

eeh_status eeh_lever_damped_mode(const eeh_params *p, eeh_lever_mode *m, eeh_error *err);

/* The lever's half-power band f_n (1 - zeta) .. f_n (1 + zeta) (Hz). */
void eeh_lever_band(const eeh_lever_mode *m, double *f_lo, double *f_hi);

/* Groups of eeh_modes_report entries. */
typedef enum {
    EEH_MODE_VEHICLE = 0,    /* vehicle on rigid track (wheels on their contact springs) */
    EEH_MODE_TRACK = 1,      /* track characteristic frequencies (closed forms) */
    EEH_MODE_EXCITATION = 2, /* excitation frequencies at vehicle.speed */
    EEH_MODE_LEVER = 3,      /* the lever (eeh.mount = lever) */
    EEH_MODE_GROUPS = 4
} eeh_mode_group;

/* "vehicle", "track", "excitation", "lever". */
const char *eeh_mode_group_name(int group);

typedef struct eeh_mode_entry {
    int group;        /* eeh_mode_group */
    char label[64];   /* e.g. "body bounce", "pinned-pinned" */
    double f;         /* Hz; NAN = not defined (e.g. passing frequencies at speed 0) */
    char note[160];   /* how it was obtained, one line */
} eeh_mode_entry;

#define EEH_MODES_MAX 32

typedef struct eeh_modes_report {
    size_t n;                         /* entries used, grouped in eeh_mode_group order */
    eeh_mode_entry e[EEH_MODES_MAX];
    double speed;                     /* m/s, vehicle.speed the excitations are for */
    double contact_k;                 /* N/m, wheel-rail contact stiffness k_h in the vehicle modes */
    double point_stiffness;           /* N/m, static track stiffness under a load at the observation point */
    double point_stiffness_zimmermann;/* N/m, 2 k_f / beta (continuous foundation k_f = k_series / spacing) */
    eeh_lever_mode lever;             /* the first lever mode, undamped and damped (eeh.mount = lever; else NAN) */
    double lever_band_lo, lever_band_hi; /* Hz, its half-power band f_n (1 -+ zeta) (eeh_lever_band) */
} eeh_modes_report;

/* All the frequencies for the parameters:
 *
 * vehicle: eigenvalues of the assembled model's vehicle block of M and K
 *   (LAPACK dsygv) with every wheel on its contact spring k_h to rigid
 *   ground, ascending; each labelled by the DOF group holding most of its
 *   kinetic energy (body bounce, body pitch, bogie bounce, bogie pitch,
 *   wheelset on contact spring), with the relative sign pattern of the two
 *   bogies / four wheels. vehicle.kind = wheelset: the one wheelset mass on
 *   k_h; kind = loads: none.
 * track: closed forms per rail seat, not eigenvalues of the FE track (the
 *   finite track's lowest modes depend on its length and ends, not on the
 *   track near the observation point):
 *   - the support chain with the rail mass of one bay (rail.mass x spacing)
 *     on the pad, mass1 on layer 2, mass2 on layer 3 (per track.layers):
 *     1, 2 or 3 frequencies ("rail on pad", "slab share on layer 2", ...);
 *   - pinned-pinned: f_pp = (pi / s)^2 sqrt(EI / m) / (2 pi);
 *   - P2-type wheel-on-track: the wheelset share of one rail (0.5 M_w) on
 *     the static track point stiffness at the observation point (a static
 *     solve of the model under a load there, without the EEH) in series
 *     with k_h; the track's participating mass is left out (an upper bound).
 * excitation: axle passing v / (2 l_t), bogie passing v / (2 l_c), car
 *   passing v / (2 l_c + 2 l_t) (first to last axle of one car; the car
 *   overhangs are not parameters), support passing v / s, and the
 *   irregularity's band v / lambda_max .. v / lambda_min (random kinds) or
 *   v / lambda (harmonic). NAN at speed 0.
 * lever: the first 3 lever frequencies (eeh_lever_modes) when
 *   eeh.mount = lever, and r->lever: the first damped mode with the
 *   harvester (eeh_lever_damped_mode: lever_zeta, lever_modal_mass of the
 *   summary) and its half-power band. band_share needs the PAF reference
 *   run: it is a summary figure only. */
eeh_status eeh_modes(const eeh_params *p, eeh_modes_report *r, eeh_error *err);

#ifdef __cplusplus
}
#endif
#endif

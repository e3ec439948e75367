/* eeh/irregularity.h: vertical track irregularity r(s).
 *
 * s is the track coordinate in metres measured from the observation point
 * (s = x - x_obs); r is positive when the rail surface is LOWER (a dip), so
 * the wheel follows it downward. Kinds: none, harmonic, dip, bump, random
 * samples of published PSDs (German high-speed low/high interference, Chinese
 * high-speed ballastless TB/T 3352-2014, US FRA class 6), or a CSV profile. */
#ifndef EEH_IRREGULARITY_H
#define EEH_IRREGULARITY_H

#include <stddef.h>
#include <stdint.h>
#include "eeh/params.h"
#include "eeh/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct eeh_irreg eeh_irreg;

/* Build the irregularity of the parameters for s in [s_min, s_max] (m).
 * Random kinds draw their sample once here from irregularity.seed. */
eeh_status eeh_irreg_create(const eeh_params *p, double s_min, double s_max, eeh_irreg **out, eeh_error *err);
void eeh_irreg_destroy(eeh_irreg *ir);
/* r(s) in m. */
double eeh_irreg_at(const eeh_irreg *ir, double s);

/* One-sided target PSD of a random kind, G(n) in m^2/(cycle/m) at spatial
 * frequency n in cycles/m (G(n) = 2 pi S(Omega = 2 pi n)). NAN for
 * non-random kinds. */
double eeh_irreg_psd(int kind, double n);

/* The project's deterministic PRNG (splitmix64-seeded xoshiro256**). */
typedef struct eeh_rng { uint64_t s[4]; } eeh_rng;
void eeh_rng_seed(eeh_rng *r, uint64_t seed);
uint64_t eeh_rng_next(eeh_rng *r);
double eeh_rng_uniform(eeh_rng *r); /* in [0, 1) */

#ifdef __cplusplus
}
#endif
#endif

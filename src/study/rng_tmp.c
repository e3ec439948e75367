/* rng_tmp.c: TEMPORARY copy of the project PRNG (eeh_rng_*, declared in
 * include/eeh/irregularity.h) so the study code links before the irreg
 * branch lands on main. Same algorithm as the irreg helper's
 * src/model/irregularity.c (splitmix64-seeded xoshiro256**), so results do
 * not change when this file is deleted at the merge of main. */
#include "eeh/irregularity.h"

static uint64_t splitmix64(uint64_t *x)
{
    uint64_t z = (*x += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

void eeh_rng_seed(eeh_rng *r, uint64_t seed)
{
    uint64_t x = seed;
    for (int i = 0; i < 4; i++) r->s[i] = splitmix64(&x);
}

uint64_t eeh_rng_next(eeh_rng *r)
{
    uint64_t *s = r->s;
    uint64_t result = rotl(s[1] * 5, 7) * 9;
    uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return result;
}

double eeh_rng_uniform(eeh_rng *r) { return (double)(eeh_rng_next(r) >> 11) * 0x1.0p-53; }

/* rainflow.h: rainflow cycle counting of a sampled history, per ASTM
 * E1049-85 (reapproved 2017), Sec. 5.4.4 "Rainflow Counting", and Miner's
 * damage sum with a Basquin S-N curve (internal).
 *
 * The history is fed one sample at a time (eeh_rainflow_add): the samples
 * are reduced to their peaks and valleys (reversals; a plateau counts
 * once) and each reversal goes through the standard's steps on a stack of
 * the reversals not yet closed:
 *   1. read the next reversal; 2. with fewer than three points on the
 *   stack go to 1; X = the range of the two most recent points, Y = the
 *   range before it; 3. if X < Y go to 1; 4. if Y contains the starting
 *   point S (the stack's first point), count Y as one half cycle and
 *   discard its first point (S moves to Y's second point), go to 2;
 *   5. else count Y as one cycle, discard both its points, go to 2.
 * At the end of the history (eeh_rainflow_finish) each range left on the
 * stack counts as one half cycle (step 6). Every cycle goes to the
 * caller's sink with its range, mean and count (0.5 or 1). The stack
 * grows as needed (a ringing-down history keeps every converging reversal
 * until the end). */
#ifndef EEH_OBSERVE_RAINFLOW_H
#define EEH_OBSERVE_RAINFLOW_H

#include <stddef.h>

/* range (the history's unit), mean, count: 0.5 (half cycle) or 1 */
typedef void (*eeh_rainflow_sink)(void *ctx, double range, double mean, double count);

typedef struct eeh_rainflow {
    eeh_rainflow_sink sink;
    void *ctx;
    double *tp;        /* reversals on the stack, tp[0] = the starting point S */
    size_t n, cap;
    double last;       /* the last reversal pushed */
    double cand;       /* the running extreme since it (a reversal candidate) */
    int dir;           /* +1 rising, -1 falling towards cand, 0 = no candidate yet */
    size_t samples;    /* samples added */
    int failed;        /* out of memory: the count is incomplete */
} eeh_rainflow;

void eeh_rainflow_init(eeh_rainflow *r, eeh_rainflow_sink sink, void *ctx);
/* Add one sample; -1 when out of memory (r->failed set). */
int eeh_rainflow_add(eeh_rainflow *r, double x);
/* The history's last sample is its last reversal; count the residue as
 * half cycles (step 6). -1 if a sample was lost to memory. */
int eeh_rainflow_finish(eeh_rainflow *r);
void eeh_rainflow_free(eeh_rainflow *r);

/* A Basquin S-N curve in stress ranges: N(ds) = (C / ds)^m cycles to
 * failure for ds >= limit, none below (an endurance limit); C^m =
 * N_ref ds_ref^m from the codes' reference strength ds_ref at N_ref
 * cycles. */
typedef struct eeh_sn_curve {
    double m;          /* 1, Basquin exponent (slope of log N over log ds) */
    double C;          /* Pa, Basquin coefficient: the range that fails in one cycle */
    double limit;      /* Pa, endurance limit: ranges below it do no damage */
} eeh_sn_curve;

/* Miner's damage of `count` cycles of range ds: count (ds / C)^m, 0 below
 * the limit. */
double eeh_sn_damage(const eeh_sn_curve *sn, double ds, double count);

/* Miner's sum over a history, counted by rainflow (a sink for
 * eeh_rainflow). */
typedef struct eeh_miner {
    eeh_sn_curve sn;
    double damage;     /* 1, sum of count (ds / C)^m */
    double range_max;  /* largest range counted (the history's unit) */
    double cycles;     /* cycles counted (halves as 0.5), all ranges */
} eeh_miner;

void eeh_miner_sink(void *ctx, double range, double mean, double count);

#endif

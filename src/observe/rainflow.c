/* rainflow.c: ASTM E1049-85 rainflow counting and Miner's sum (see
 * rainflow.h). */
#include "observe/rainflow.h"

#include <math.h>
#include <stdlib.h>

void eeh_rainflow_init(eeh_rainflow *r, eeh_rainflow_sink sink, void *ctx)
{
    *r = (eeh_rainflow){0};
    r->sink = sink;
    r->ctx = ctx;
}

void eeh_rainflow_free(eeh_rainflow *r)
{
    free(r->tp);
    r->tp = NULL;
    r->n = r->cap = 0;
}

static void count(eeh_rainflow *r, double a, double b, double c)
{
    r->sink(r->ctx, fabs(b - a), 0.5 * (a + b), c);
}

/* steps 1-5 for one reversal */
static int push(eeh_rainflow *r, double x)
{
    if (r->n == r->cap) {
        size_t cap = r->cap ? 2 * r->cap : 64;
        double *t = realloc(r->tp, cap * sizeof *t);
        if (!t) {
            r->failed = 1;
            return -1;
        }
        r->tp = t;
        r->cap = cap;
    }
    r->tp[r->n++] = x;
    r->last = x;
    while (r->n >= 3) {
        double *p = r->tp + r->n - 3;
        double X = fabs(p[2] - p[1]), Y = fabs(p[1] - p[0]);
        if (X < Y) break;
        if (r->n == 3) { /* Y contains the starting point: a half cycle, S moves on */
            count(r, p[0], p[1], 0.5);
            p[0] = p[1];
            p[1] = p[2];
            r->n = 2;
        } else {
            count(r, p[0], p[1], 1.0);
            p[0] = p[2];
            r->n -= 2;
        }
    }
    return 0;
}

int eeh_rainflow_add(eeh_rainflow *r, double x)
{
    if (r->failed) return -1;
    if (r->samples++ == 0) return push(r, x);
    if (r->dir == 0) {
        if (x != r->last) {
            r->cand = x;
            r->dir = x > r->last ? 1 : -1;
        }
        return 0;
    }
    if ((x - r->cand) * r->dir > 0) {
        r->cand = x; /* still rising (falling) */
        return 0;
    }
    if (x == r->cand) return 0; /* a plateau: one reversal */
    /* the direction turned: cand was a peak (valley) */
    if (push(r, r->cand)) return -1;
    r->cand = x;
    r->dir = -r->dir;
    return 0;
}

int eeh_rainflow_finish(eeh_rainflow *r)
{
    if (r->failed) return -1;
    if (r->dir != 0 && push(r, r->cand)) return -1;
    r->dir = 0;
    for (size_t i = 0; i + 1 < r->n; i++) count(r, r->tp[i], r->tp[i + 1], 0.5);
    r->n = 0;
    return 0;
}

double eeh_sn_damage(const eeh_sn_curve *sn, double ds, double count)
{
    if (!(ds >= sn->limit) || ds <= 0) return 0.0;
    return count * pow(ds / sn->C, sn->m);
}

void eeh_miner_sink(void *ctx, double range, double mean, double count)
{
    (void)mean;
    eeh_miner *mi = ctx;
    mi->damage += eeh_sn_damage(&mi->sn, range, count);
    if (range > mi->range_max) mi->range_max = range;
    mi->cycles += count;
}

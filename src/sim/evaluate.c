/* evaluate.c: one design evaluation (the run plus its companion runs). */
#include <math.h>
#include <stdlib.h>

#include "eeh/evaluate.h"

struct eeh_evaluator {
    int unused;
};

eeh_status eeh_evaluator_create(eeh_evaluator **out, eeh_error *err)
{
    *out = calloc(1, sizeof **out);
    return *out ? EEH_OK : eeh_fail(err, EEH_E_NOMEM, "out of memory");
}

void eeh_evaluator_destroy(eeh_evaluator *ev) { free(ev); }

/* Shifted Rastrigin: f = dx^2 + dy^2 + 10 (2 - cos 2 pi dx - cos 2 pi dy),
 * dx = x - 0.3, dy = y + 0.7; unique global minimum f = 0 at (0.3, -0.7),
 * local minima near every integer offset. */
static double analytic(const eeh_params *p)
{
    const double pi = 3.14159265358979323846;
    double dx = p->analytic_x - 0.3, dy = p->analytic_y + 0.7;
    return dx * dx + dy * dy + 10.0 * (2.0 - cos(2 * pi * dx) - cos(2 * pi * dy));
}

static void summary_nan(eeh_summary *s)
{
    double *d = (double *)s;
    for (size_t i = 0; i < sizeof *s / sizeof(double); i++) d[i] = NAN;
}

eeh_status eeh_evaluate(eeh_evaluator *ev, const eeh_params *p, eeh_trace *tr, eeh_summary *s, eeh_error *err)
{
    (void)ev;
    summary_nan(s);
    if (p->run_kind == EEH_RUN_ANALYTIC) {
        s->analytic_f = analytic(p);
        s->steps = 0;
        s->wall_time = 0;
        return EEH_OK;
    }
    return eeh_run(p, tr, s, err);
}

/* run.c: one run: model -> static equilibrium -> integrator -> trace ->
 * window metrics. */
#include <math.h>
#include <stdlib.h>
#include <time.h>

#include "eeh/sim.h"
#include "sim/companion.h"
#include "model/model.h"
#include "observe/record.h"
#include "solve/integrator.h"

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

eeh_status eeh_run(const eeh_params *p, eeh_trace *tr_out, eeh_summary *s, eeh_error *err)
{
    return eeh_run_progress(p, tr_out, s, NULL, err);
}

eeh_status eeh_run_progress(const eeh_params *p, eeh_trace *tr_out, eeh_summary *s, const eeh_progress *pg,
                            eeh_error *err)
{
    double t0 = now();
    eeh_summary_clear(s);
    eeh_model *m = NULL;
    eeh_run_plan pl;
    eeh_status st = eeh_run_plan_get(p, &pl, err); /* length and resolution, before anything is built */
    if (st != EEH_OK) return st;
    st = eeh_model_create(p, &m, err);
    if (st != EEH_OK) return st;
    eeh_trace local = {0}, *tr = tr_out ? tr_out : &local;
    double *q0 = malloc(m->n * sizeof *q0), *v0 = malloc(m->n * sizeof *v0);
    double *P0 = malloc((m->n_wheels > 0 ? (size_t)m->n_wheels : 1) * sizeof *P0);
    if (!q0 || !v0 || !P0) {
        free(q0);
        free(v0);
        free(P0);
        eeh_model_destroy(m);
        return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    }
    st = eeh_model_start(m, q0, v0, P0, err);
    eeh_recorder rec;
    eeh_recorder_init(&rec, m, tr);
    if (pg && pg->fn) {
        rec.progress = pg->fn;
        rec.progress_ctx = pg->ctx;
        rec.progress_run = pg->run;
    }
    size_t steps = 0;
    if (st == EEH_OK) {
        eeh_observer obs = {&rec, eeh_recorder_sample};
        m->store_v = rec.store_v;
        st = p->integrator == EEH_INT_CVODE ? eeh_cvode_run(m, q0, v0, P0, &obs, &steps, err)
                                            : eeh_newmark_run(m, q0, v0, P0, &obs, &steps, err);
        if (st == EEH_OK && rec.failed) st = eeh_fail(err, EEH_E_NOMEM, "out of memory recording the trace");
    }
    if (st == EEH_OK) {
        eeh_recorder_metrics(&rec, s);
        s->steps = (double)steps;
    }
    free(q0);
    free(v0);
    free(P0);
    eeh_model_destroy(m);
    if (!tr_out) eeh_trace_destroy(&local);
    s->wall_time = now() - t0;
    return st;
}

eeh_status eeh_run_check(const eeh_params *p, eeh_error *err)
{
    eeh_status st = eeh_params_check(p, err);
    if (st != EEH_OK || p->run_kind != EEH_RUN_TRACK) return st;
    eeh_model *m = NULL;
    st = eeh_model_create(p, &m, err);
    eeh_model_destroy(m);
    return st;
}

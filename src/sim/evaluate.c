/* evaluate.c: one design evaluation (the run plus its companion runs).
 *
 * eeh.mount = lever, two-way: the lever run, the PAF reference (the same
 * harvester, same C_l, directly on the rail: eeh.mount = rail, everything
 * else equal) and the same problem without the EEH (eeh.mount = none):
 *     paf = (tip_vel_rms / ref_vel_rms)^2     (paper Eq. 18, same window)
 * and the with/without figures. One-way: the no-EEH run's recorded rail and
 * slab motion drives the lever alone (sim/oneway.c); the reference velocity
 * is then the undisturbed rail's (v_rail - v_slab), the vehicle-track
 * figures are the no-EEH run's, and the with/without changes are NAN (one-way
 * cannot see them). eeh.mount = rail: paf = 1 by definition.
 *
 * Cache: the no-EEH run (with its trace, the one-way drive) is keyed by every
 * registry parameter except lever.*, harvester.* and eeh.*; the reference
 * run by every parameter except lever.* and eeh.* (it depends on the
 * harvester). A study that varies only lever keys pays for each once. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "eeh/evaluate.h"
#include "eeh/modes.h"
#include "model/lever.h"
#include "sim/companion.h"

typedef struct cached_run {
    int valid;
    eeh_params p;    /* the parameters it was run with */
    eeh_summary s;
    eeh_trace tr;    /* kept for the no-EEH run only */
} cached_run;

struct eeh_evaluator {
    cached_run noeeh, ref;
    eeh_progress_fn progress; /* optional */
    void *progress_ctx;
};

void eeh_evaluator_set_progress(eeh_evaluator *ev, eeh_progress_fn fn, void *ctx)
{
    ev->progress = fn;
    ev->progress_ctx = ctx;
}

/* eeh_run, reporting progress under the run's name */
static eeh_status run_named(const eeh_evaluator *ev, const char *name, const eeh_params *p, eeh_trace *tr,
                            eeh_summary *s, eeh_error *err)
{
    eeh_progress pg = {ev->progress, ev->progress_ctx, name};
    return eeh_run_progress(p, tr, s, &pg, err);
}

eeh_status eeh_evaluator_create(eeh_evaluator **out, eeh_error *err)
{
    *out = calloc(1, sizeof **out);
    return *out ? EEH_OK : eeh_fail(err, EEH_E_NOMEM, "out of memory");
}

void eeh_evaluator_destroy(eeh_evaluator *ev)
{
    if (!ev) return;
    eeh_trace_free(&ev->noeeh.tr);
    eeh_trace_free(&ev->ref.tr);
    free(ev);
}

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Shifted Rastrigin: f = dx^2 + dy^2 + 10 (2 - cos 2 pi dx - cos 2 pi dy),
 * dx = x - 0.3, dy = y + 0.7; unique global minimum f = 0 at (0.3, -0.7),
 * local minima near every integer offset. */
static double analytic(const eeh_params *p)
{
    const double pi = 3.14159265358979323846;
    double dx = p->analytic_x - 0.3, dy = p->analytic_y + 0.7;
    return dx * dx + dy * dy + 10.0 * (2.0 - cos(2 * pi * dx) - cos(2 * pi * dy));
}

static int skipped(const char *key, int skip_harvester)
{
    return strncmp(key, "lever.", 6) == 0 || strncmp(key, "eeh.", 4) == 0 ||
           (skip_harvester && strncmp(key, "harvester.", 10) == 0);
}

/* Equal in every registry parameter except the skipped groups. */
static int same_params(const eeh_params *a, const eeh_params *b, int skip_harvester)
{
    size_t n;
    const eeh_param_info *t = eeh_param_table(&n);
    for (size_t i = 0; i < n; i++) {
        if (skipped(t[i].key, skip_harvester)) continue;
        if (t[i].type == EEH_PT_PATH) {
            if (strcmp((const char *)a + t[i].offset, (const char *)b + t[i].offset) != 0) return 0;
            continue;
        }
        double x, y;
        eeh_params_get_number(a, t[i].key, &x, NULL);
        eeh_params_get_number(b, t[i].key, &y, NULL);
        if (!(x == y)) return 0;
    }
    return 1;
}

/* The cached companion run with mount (none or rail), run if needed. */
static eeh_status companion(const eeh_evaluator *ev, cached_run *c, const eeh_params *p, int mount, int keep_trace,
                            eeh_error *err)
{
    int skip_h = mount == EEH_MOUNT_NONE;
    if (c->valid && same_params(&c->p, p, skip_h)) return EEH_OK;
    c->valid = 0;
    c->p = *p;
    c->p.mount = mount;
    c->p.coupling = EEH_COUPLING_TWO_WAY;
    eeh_summary_clear(&c->s);
    eeh_status st = run_named(ev, mount == EEH_MOUNT_NONE ? "no-EEH companion run" : "PAF reference run", &c->p,
                              keep_trace ? &c->tr : NULL, &c->s, err);
    if (st != EEH_OK) {
        eeh_error_prefix(err, "%s run: ", mount == EEH_MOUNT_NONE ? "no-EEH companion" : "PAF reference");
        return st;
    }
    c->valid = 1;
    return EEH_OK;
}

static void with_without(eeh_summary *s, const eeh_summary *ns)
{
    s->noeeh_force_max = ns->force_max;
    s->noeeh_acc_rms = ns->rail_acc_rms;
    s->noeeh_acc_max = ns->rail_acc_max;
    s->force_increase = s->force_max / ns->force_max - 1.0;
    s->acc_rms_change = s->rail_acc_rms / ns->rail_acc_rms - 1.0;
    s->acc_max_change = s->rail_acc_max / ns->rail_acc_max - 1.0;
}

/* the vehicle-track part of a summary (everything before the harvester block) */
static void copy_track_part(eeh_summary *dst, const eeh_summary *src)
{
    memcpy(dst, src, offsetof(eeh_summary, paf));
}

static eeh_status evaluate_track(eeh_evaluator *ev, const eeh_params *p, eeh_trace *tr, eeh_summary *s, eeh_error *err)
{
    if (p->mount == EEH_MOUNT_NONE) return run_named(ev, "run", p, tr, s, err);
    eeh_status st = companion(ev, &ev->noeeh, p, EEH_MOUNT_NONE, 1, err);
    if (st != EEH_OK) return st;
    const eeh_summary *ns = &ev->noeeh.s;
    if (p->mount == EEH_MOUNT_RAIL) {
        st = run_named(ev, "rail harvester run", p, tr, s, err);
        if (st != EEH_OK) return st;
        s->paf = s->paf_rigid = 1.0;
        s->ref_vel_rms = s->tip_vel_rms;
        s->ref_power_mean = s->power_mean;
        with_without(s, ns);
        return EEH_OK;
    }
    double f1;
    st = eeh_lever_modes(p, &f1, 1, err);
    if (st != EEH_OK) return st;
    if (p->coupling == EEH_COUPLING_ONE_WAY) {
        double F_rms = NAN, F_freq = NAN;
        copy_track_part(s, ns);
        st = eeh_oneway_run(p, &ev->noeeh.tr, ns->window_start, ns->window_end, tr, s, &F_rms, &F_freq, err);
        if (st != EEH_OK) return st;
        s->ref_power_mean = eeh_harvester_Cl(p) * s->ref_vel_rms * s->ref_vel_rms;
        s->oneway_error = eeh_oneway_error(p, F_rms, F_freq, ns->rail_vel_rms);
    } else {
        st = companion(ev, &ev->ref, p, EEH_MOUNT_RAIL, 0, err);
        if (st != EEH_OK) return st;
        st = run_named(ev, "lever run", p, tr, s, err);
        if (st != EEH_OK) return st;
        s->ref_vel_rms = ev->ref.s.tip_vel_rms;
        s->ref_power_mean = ev->ref.s.power_mean;
        with_without(s, ns);
    }
    s->lever_f1 = f1;
    s->paf_rigid = p->lever_ratio * p->lever_ratio;
    s->paf = (s->tip_vel_rms / s->ref_vel_rms) * (s->tip_vel_rms / s->ref_vel_rms);
    return EEH_OK;
}

/* dst = a copy of src (names and units are static strings, shared) */
static eeh_status trace_copy(eeh_trace *dst, const eeh_trace *src, eeh_error *err)
{
    eeh_trace_free(dst);
    if (src->n_samples == 0) return EEH_OK;
    size_t n = src->n_samples * src->n_channels;
    double *d = malloc(n * sizeof *d);
    if (!d) return eeh_fail(err, EEH_E_NOMEM, "out of memory copying the no-EEH trace");
    memcpy(d, src->data, n * sizeof *d);
    *dst = *src;
    dst->data = d;
    dst->cap = src->n_samples;
    return EEH_OK;
}

eeh_status eeh_evaluate_traces(eeh_evaluator *ev, const eeh_params *p, eeh_trace *tr, eeh_trace *tr_noeeh,
                               eeh_summary *s, eeh_error *err)
{
    if (tr_noeeh) eeh_trace_free(tr_noeeh);
    eeh_status st = eeh_evaluate(ev, p, tr, s, err);
    if (st != EEH_OK || !tr_noeeh || !ev || p->run_kind != EEH_RUN_TRACK || p->mount == EEH_MOUNT_NONE) return st;
    return ev->noeeh.valid ? trace_copy(tr_noeeh, &ev->noeeh.tr, err) : EEH_OK;
}

eeh_status eeh_evaluate(eeh_evaluator *ev, const eeh_params *p, eeh_trace *tr, eeh_summary *s, eeh_error *err)
{
    double t0 = now();
    eeh_summary_clear(s);
    eeh_status st;
    if (p->run_kind == EEH_RUN_ANALYTIC) {
        s->analytic_f = analytic(p);
        s->steps = 0;
        s->wall_time = 0;
        return EEH_OK;
    }
    if (p->run_kind == EEH_RUN_SHAKER)
        st = eeh_shaker_run(p, tr, s, err);
    else if (!ev)
        st = eeh_fail(err, EEH_E_INPUT, "eeh_evaluate: a track run needs an evaluator (eeh_evaluator_create)");
    else
        st = evaluate_track(ev, p, tr, s, err);
    s->wall_time = now() - t0;
    return st;
}

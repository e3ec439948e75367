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
 * registry parameter except lever.*, harvester.*, eeh.mount and
 * eeh.coupling; the reference run by every parameter except lever.*,
 * eeh.mount and eeh.coupling (it depends on the harvester; the array
 * layout eeh.count/pitch/positions sets the mesh and window of both). A study that varies only lever keys pays for each once.
 * The runs live in an eeh_companions store: private to one evaluator (the
 * last two runs), or shared by every evaluator of a study, its threads and
 * its scenarios, so each scenario's companions are computed once per study.
 * The store's lock guards only its list; runs are computed outside it, and
 * a second request for a run in progress waits for the first. */
#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "eeh/evaluate.h"
#include "eeh/modes.h"
#include "model/lever.h"
#include "model/spectrum.h"
#include "observe/harvest.h"
#include "observe/record.h"
#include "sim/companion.h"

/* One companion run in a store: its parameters (kind and coupling already
 * set), summary and (no-EEH run only) trace. Immutable once done, so any
 * number of threads may read it while they hold it (users > 0). */
typedef struct comp_entry {
    int done;              /* 0 while being computed (others wait on cv) */
    int has_trace;         /* tr was recorded (an evaluation that needs it takes no entry without) */
    const eeh_attach_ops *att; /* the kind it mounts: NULL (the no-EEH run) or a PAF reference (model/attach.h) */
    uint64_t key;          /* hash of the parameters it depends on */
    eeh_params p;
    eeh_summary s;
    eeh_trace tr;
    int users;             /* evaluations holding it */
    unsigned long used;    /* tick of the last use (least recently used is evicted first) */
    struct comp_entry *next;
} comp_entry;

struct eeh_companions {
    pthread_mutex_t mu;
    pthread_cond_t cv;
    comp_entry *head;
    size_t n, max;         /* entries held, bound (0 = unbounded) */
    unsigned long tick;
    long runs, hits;
};

struct eeh_evaluator {
    eeh_companions *cc;
    int own;               /* cc is private (eeh_evaluator_create) */
    long comp_runs;        /* companion runs computed for it (under cc->mu: its companion threads count too) */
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

eeh_status eeh_companions_create(eeh_companions **out, size_t max_runs, eeh_error *err)
{
    eeh_companions *c = calloc(1, sizeof *c);
    if (!c) return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    pthread_mutex_init(&c->mu, NULL);
    pthread_cond_init(&c->cv, NULL);
    c->max = max_runs;
    *out = c;
    return EEH_OK;
}

static void entry_free(comp_entry *en)
{
    eeh_trace_destroy(&en->tr);
    free(en);
}

void eeh_companions_destroy(eeh_companions *c)
{
    if (!c) return;
    for (comp_entry *en = c->head, *nx; en; en = nx) {
        nx = en->next;
        entry_free(en);
    }
    pthread_mutex_destroy(&c->mu);
    pthread_cond_destroy(&c->cv);
    free(c);
}

void eeh_companions_counts(eeh_companions *c, long *runs, long *hits)
{
    pthread_mutex_lock(&c->mu);
    if (runs) *runs = c->runs;
    if (hits) *hits = c->hits;
    pthread_mutex_unlock(&c->mu);
}

eeh_status eeh_evaluator_create_shared(eeh_evaluator **out, eeh_companions *cc, eeh_error *err)
{
    eeh_evaluator *ev = calloc(1, sizeof *ev);
    if (!ev) return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    ev->cc = cc;
    if (!cc) {
        /* private: the last no-EEH and reference runs, as a study that
         * varies only lever keys needs */
        eeh_status st = eeh_companions_create(&ev->cc, 2, err);
        if (st) {
            free(ev);
            return st;
        }
        ev->own = 1;
    }
    *out = ev;
    return EEH_OK;
}

eeh_status eeh_evaluator_create(eeh_evaluator **out, eeh_error *err) { return eeh_evaluator_create_shared(out, NULL, err); }

long eeh_evaluator_companion_runs(const eeh_evaluator *ev) { return ev ? ev->comp_runs : 0; }

void eeh_evaluator_destroy(eeh_evaluator *ev)
{
    if (!ev) return;
    if (ev->own) eeh_companions_destroy(ev->cc);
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

/* Keys a companion run does not depend on: the lever, the EEH's mount and
 * coupling (the companions set their own), how a one-way lever run is
 * solved (eeh.oneway_method: both methods share one drive) and, for the no-EEH run, the
 * harvester. The array's layout (eeh.count, eeh.pitch, eeh.positions) is
 * kept: it sets the mesh and the window of every run of the evaluation. */
static int skipped(const char *key, int skip_harvester)
{
    return strncmp(key, "lever.", 6) == 0 || strcmp(key, "eeh.mount") == 0 || strcmp(key, "eeh.coupling") == 0 ||
           strcmp(key, "eeh.oneway_method") == 0 || (skip_harvester && strncmp(key, "harvester.", 10) == 0);
}

/* Whether the companion run mounting att skips the harvester keys (the
 * no-EEH run, att NULL, does; the PAF reference depends on the harvester). */
static int skip_of(const eeh_attach_ops *att) { return att == NULL; }

/* Hash of every registry parameter except the skipped groups (read through
 * the table's offsets: this runs once per evaluation). */
static uint64_t params_key(const eeh_params *p, int skip_harvester)
{
    size_t n;
    const eeh_param_info *t = eeh_param_table(&n);
    uint64_t h = 14695981039346656037ULL;
    for (size_t i = 0; i < n; i++) {
        if (skipped(t[i].key, skip_harvester)) continue;
        const unsigned char *f = (const unsigned char *)p + t[i].offset, *b = f;
        size_t len;
        double d;
        if (t[i].type == EEH_PT_PATH || t[i].type == EEH_PT_LIST) {
            len = strlen((const char *)f);
        } else if (t[i].type == EEH_PT_REAL) {
            d = *(const double *)f;
            if (d == 0) d = 0.0;
            b = (const unsigned char *)&d, len = sizeof d;
        } else {
            len = sizeof(int);
        }
        for (size_t k = 0; k < len; k++) h = (h ^ b[k]) * 1099511628211ULL;
        h = (h ^ 0xff) * 1099511628211ULL; /* field separator */
    }
    return h;
}

/* Equal in every registry parameter except the skipped groups. */
static int same_params(const eeh_params *a, const eeh_params *b, int skip_harvester)
{
    size_t n;
    const eeh_param_info *t = eeh_param_table(&n);
    for (size_t i = 0; i < n; i++) {
        if (skipped(t[i].key, skip_harvester)) continue;
        const char *x = (const char *)a + t[i].offset, *y = (const char *)b + t[i].offset;
        if (t[i].type == EEH_PT_PATH || t[i].type == EEH_PT_LIST) {
            if (strcmp(x, y) != 0) return 0;
        } else if (t[i].type == EEH_PT_REAL) {
            if (!(*(const double *)x == *(const double *)y)) return 0;
        } else if (*(const int *)x != *(const int *)y) {
            return 0;
        }
    }
    return 1;
}

/* Drop least recently used entries nobody holds while over the bound. */
static void evict(eeh_companions *c)
{
    while (c->max && c->n > c->max) {
        comp_entry **victim = NULL;
        for (comp_entry **pp = &c->head; *pp; pp = &(*pp)->next)
            if ((*pp)->done && (*pp)->users == 0 && (!victim || (*pp)->used < (*victim)->used)) victim = pp;
        if (!victim) return;
        comp_entry *en = *victim;
        *victim = en->next;
        entry_free(en);
        c->n--;
    }
}

static void release(eeh_companions *c, comp_entry *en)
{
    if (!en) return;
    pthread_mutex_lock(&c->mu);
    en->users--;
    evict(c);
    pthread_mutex_unlock(&c->mu);
}

/* The entry of the run of p mounting att (its key: params_key) in c,
 * finished or not (done_only: finished only); need_trace: one with its
 * trace. Under c->mu. */
static comp_entry *lookup(eeh_companions *c, const eeh_params *p, const eeh_attach_ops *att, uint64_t key,
                          int need_trace, int done_only)
{
    for (comp_entry *en = c->head; en; en = en->next)
        if ((en->done || !done_only) && en->att == att && en->key == key && (en->has_trace || !need_trace) &&
            same_params(&en->p, p, skip_of(att)))
            return en;
    return NULL;
}

/* A new entry for the run of p mounting att at the head of c (under
 * c->mu), or NULL when out of memory. */
static comp_entry *entry_add(eeh_companions *c, const eeh_params *p, const eeh_attach_ops *att, uint64_t key)
{
    comp_entry *en = calloc(1, sizeof *en);
    if (!en) return NULL;
    en->att = att;
    en->key = key;
    en->p = *p;
    eeh_attach_set_kind(&en->p, att);
    en->p.coupling = EEH_COUPLING_TWO_WAY;
    en->used = ++c->tick;
    en->next = c->head;
    c->head = en;
    c->n++;
    return en;
}

/* The companion run of p mounting att (NULL: the no-EEH run; or its PAF
 * reference kind), from the store or run now (once: a second thread
 * asking for the same run waits for the first). The caller holds *out
 * until release(). */
static eeh_status companion(eeh_evaluator *ev, eeh_companions *c, const eeh_params *p, const eeh_attach_ops *att,
                            int keep_trace, comp_entry **out, eeh_error *err)
{
    uint64_t key = params_key(p, skip_of(att));
    pthread_mutex_lock(&c->mu);
    for (;;) {
        comp_entry *en = lookup(c, p, att, key, keep_trace, 0);
        if (!en) break;
        if (!en->done) {
            pthread_cond_wait(&c->cv, &c->mu); /* it may be gone on failure: search again */
            continue;
        }
        en->users++;
        en->used = ++c->tick;
        c->hits++;
        pthread_mutex_unlock(&c->mu);
        *out = en;
        return EEH_OK;
    }
    comp_entry *en = entry_add(c, p, att, key);
    if (!en) {
        pthread_mutex_unlock(&c->mu);
        return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    }
    en->has_trace = keep_trace;
    en->users = 1;
    c->runs++;
    ev->comp_runs++;
    pthread_mutex_unlock(&c->mu);

    eeh_summary_clear(&en->s);
    eeh_status st = run_named(ev, att ? "PAF reference run" : "no-EEH companion run", &en->p,
                              keep_trace ? &en->tr : NULL, &en->s, err);

    pthread_mutex_lock(&c->mu);
    if (st != EEH_OK) {
        for (comp_entry **pp = &c->head; *pp; pp = &(*pp)->next)
            if (*pp == en) {
                *pp = en->next;
                break;
            }
        c->n--;
        entry_free(en);
        en = NULL;
        /* Bad input (or a data file that cannot be read) is the problem's,
         * whichever run found it: the message stays "key 'K' ..." so that
         * the caller can locate K (file:line). */
        if (st == EEH_E_SOLVER || st == EEH_E_DIVERGED)
            eeh_error_prefix(err, "%s run: ", att ? "PAF reference" : "no-EEH companion");
    } else {
        en->done = 1;
        evict(c);
    }
    pthread_cond_broadcast(&c->cv);
    pthread_mutex_unlock(&c->mu);
    *out = en;
    return st;
}

static void with_without(eeh_summary *s, const eeh_summary *ns)
{
    s->noeeh_force_max = ns->force_max;
    s->noeeh_acc_rms = ns->rail_acc_rms;
    s->noeeh_acc_max = ns->rail_acc_max;
    s->force_increase = s->force_max / ns->force_max - 1.0;
    s->acc_rms_change = s->rail_acc_rms / ns->rail_acc_rms - 1.0;
    s->acc_max_change = s->rail_acc_max / ns->rail_acc_max - 1.0;
    s->companion_contact_lost = ns->contact_lost;
    /* at the harvester(s): the same wheels at the same places, with and without */
    s->noeeh_force_max_at_eeh = ns->force_max_at_eeh;
    s->force_increase_at_eeh = s->force_max_at_eeh / ns->force_max_at_eeh - 1.0;
    for (int c = 0; c < s->n_cars && c < ns->n_cars; c++) {
        s->car_noeeh_force_max_at_eeh[c] = ns->car_force_max_at_eeh[c];
        s->car_force_increase_at_eeh[c] = s->car_force_max_at_eeh[c] / ns->car_force_max_at_eeh[c] - 1.0;
    }
    for (int k = 0; k < s->n_eeh && k < EEH_MAX_EEH; k++) {
        s->eeh_noeeh_force_max_at[k] = ns->eeh_force_max_at[k];
        s->eeh_force_increase_at[k] = s->eeh_force_max_at[k] / ns->eeh_force_max_at[k] - 1.0;
    }
}

/* ---- sharing between processes (eeh/evaluate.h) ---- */

/* The kind companion run `kind` of p mounts: the PAF reference's (a kind
 * that is its own reference: itself), none for the no-EEH run and the
 * drive. */
static const eeh_attach_ops *kind_att(const eeh_params *p, int kind)
{
    const eeh_attach_ops *k = eeh_attach_kind(p);
    if (kind != EEH_COMPANION_REFERENCE || !k) return NULL;
    return k->reference ? k->reference : k;
}

int eeh_companions_shareable(const eeh_params *p, int kinds[2])
{
    const eeh_attach_ops *k = p->run_kind == EEH_RUN_TRACK ? eeh_attach_kind(p) : NULL;
    if (!k) return 0;
    if (eeh_attach_oneway(p)) {
        kinds[0] = EEH_COMPANION_DRIVE;
        return 1;
    }
    int n = 0;
    kinds[n++] = EEH_COMPANION_NOEEH;
    if (k->reference) kinds[n++] = EEH_COMPANION_REFERENCE;
    return n;
}

uint64_t eeh_companion_key(const eeh_params *p, int kind)
{
    return params_key(p, skip_of(kind_att(p, kind))) * 4 + (uint64_t)(kind & 3);
}

eeh_status eeh_companion_run(eeh_evaluator *ev, const eeh_params *p, int kind, eeh_summary *s, eeh_error *err)
{
    comp_entry *en = NULL;
    eeh_status st = companion(ev, ev->cc, p, kind_att(p, kind), kind == EEH_COMPANION_DRIVE, &en, err);
    if (st == EEH_OK) *s = en->s;
    release(ev->cc, en);
    return st;
}

/* The finished entry of companion run `kind` of p in c (DRIVE: with its
 * trace), or NULL (under c->mu) */
static comp_entry *find_done(eeh_companions *c, const eeh_params *p, int kind)
{
    const eeh_attach_ops *att = kind_att(p, kind);
    return lookup(c, p, att, params_key(p, skip_of(att)), kind == EEH_COMPANION_DRIVE, 1);
}

int eeh_companions_find(eeh_companions *c, const eeh_params *p, int kind, eeh_summary *s)
{
    pthread_mutex_lock(&c->mu);
    comp_entry *en = find_done(c, p, kind);
    if (en && s) *s = en->s;
    pthread_mutex_unlock(&c->mu);
    return en != NULL;
}

/* A finished entry for run `kind` of p with summary s and (DRIVE) the
 * trace *tr, whose data it takes over (tr is left empty); nothing if c has
 * the run already. */
static eeh_status insert_done(eeh_companions *c, const eeh_params *p, int kind, const eeh_summary *s, eeh_trace *tr,
                              eeh_error *err)
{
    const eeh_attach_ops *att = kind_att(p, kind);
    uint64_t key = params_key(p, skip_of(att));
    pthread_mutex_lock(&c->mu);
    if (lookup(c, p, att, key, kind == EEH_COMPANION_DRIVE, 1)) {
        pthread_mutex_unlock(&c->mu);
        if (tr) eeh_trace_destroy(tr);
        return EEH_OK;
    }
    comp_entry *en = entry_add(c, p, att, key);
    if (!en) {
        pthread_mutex_unlock(&c->mu);
        if (tr) eeh_trace_destroy(tr);
        return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    }
    en->done = 1;
    en->s = *s;
    if (tr) {
        en->tr = *tr;
        en->has_trace = 1;
        memset(tr, 0, sizeof *tr);
    }
    evict(c);
    pthread_cond_broadcast(&c->cv);
    pthread_mutex_unlock(&c->mu);
    return EEH_OK;
}

eeh_status eeh_companions_put(eeh_companions *c, const eeh_params *p, int kind, const eeh_summary *s, eeh_error *err)
{
    if (kind == EEH_COMPANION_DRIVE)
        return eeh_fail(err, EEH_E_INPUT, "eeh_companions_put: a drive has a trace (eeh_companions_import)");
    return insert_done(c, p, kind, s, NULL, err);
}

/* The bytes of an exported run: a header, the summary, and for a drive
 * n_samples, n_channels, the names and units (NUL-terminated, in column
 * order) and the samples (doubles, row-major). One binary on both sides. */
enum { EXPORT_MAGIC = 0x45454843 /* "EEHC" */ };
typedef struct export_head {
    uint32_t magic;
    int32_t kind;
    uint64_t n_samples, n_channels, text; /* text: bytes of the names and units */
} export_head;

eeh_status eeh_companions_export(eeh_companions *c, const eeh_params *p, int kind, void **buf, size_t *len,
                                 eeh_error *err)
{
    *buf = NULL, *len = 0;
    pthread_mutex_lock(&c->mu);
    comp_entry *en = find_done(c, p, kind);
    if (!en) {
        pthread_mutex_unlock(&c->mu);
        return eeh_fail(err, EEH_E_INPUT, "eeh_companions_export: the store does not hold that run");
    }
    export_head h = {EXPORT_MAGIC, kind, 0, 0, 0};
    const eeh_trace *tr = kind == EEH_COMPANION_DRIVE ? &en->tr : NULL;
    if (tr) {
        h.n_samples = tr->n_samples, h.n_channels = tr->n_channels;
        for (size_t k = 0; k < tr->n_channels; k++) h.text += strlen(tr->names[k]) + strlen(tr->units[k]) + 2;
    }
    size_t data = (size_t)(h.n_samples * h.n_channels) * sizeof(double);
    size_t n = sizeof h + sizeof en->s + (size_t)h.text + data;
    char *b = malloc(n), *q = b;
    if (!b) {
        pthread_mutex_unlock(&c->mu);
        return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    }
    memcpy(q, &h, sizeof h), q += sizeof h;
    memcpy(q, &en->s, sizeof en->s), q += sizeof en->s;
    if (tr) {
        for (size_t k = 0; k < tr->n_channels; k++) q = stpcpy(q, tr->names[k]) + 1;
        for (size_t k = 0; k < tr->n_channels; k++) q = stpcpy(q, tr->units[k]) + 1;
        memcpy(q, tr->data, data);
    }
    pthread_mutex_unlock(&c->mu);
    *buf = b, *len = n;
    return EEH_OK;
}

eeh_status eeh_companions_import(eeh_companions *c, const eeh_params *p, int kind, const void *buf, size_t len,
                                 eeh_error *err)
{
    const char *b = buf, *end = b + len, *q = b;
    export_head h;
    eeh_summary s;
    if (len < sizeof h + sizeof s) return eeh_fail(err, EEH_E_INPUT, "eeh_companions_import: %zu bytes: too short", len);
    memcpy(&h, q, sizeof h), q += sizeof h;
    memcpy(&s, q, sizeof s), q += sizeof s;
    int drive = kind == EEH_COMPANION_DRIVE;
    if (h.magic != EXPORT_MAGIC || h.kind != kind || (drive && (h.n_channels == 0 || h.n_channels > EEH_TRACE_CHANNELS)) ||
        (!drive && (h.n_samples || h.n_channels || h.text)) || h.text > (uint64_t)(end - q) ||
        (h.n_channels && h.n_samples > (uint64_t)(end - q) / h.n_channels / sizeof(double)) ||
        (uint64_t)(end - q) != h.text + h.n_samples * h.n_channels * sizeof(double))
        return eeh_fail(err, EEH_E_INPUT, "eeh_companions_import: not an export of this kind of run (%zu bytes)", len);
    if (!drive) return insert_done(c, p, kind, &s, NULL, err);
    eeh_trace tr;
    memset(&tr, 0, sizeof tr);
    tr.n_channels = (size_t)h.n_channels;
    const char *t = q, *tend = q + h.text;
    for (size_t k = 0; k < 2 * tr.n_channels; k++) {
        const char *z = memchr(t, '\0', (size_t)(tend - t));
        if (!z) return eeh_fail(err, EEH_E_INPUT, "eeh_companions_import: channel names cut short");
        if (k < tr.n_channels) tr.names[k] = t;
        else tr.units[k - tr.n_channels] = t;
        t = z + 1;
    }
    if (t != tend || eeh_recorder_static_names(&tr))
        return eeh_fail(err, EEH_E_INPUT, "eeh_companions_import: a channel this eeh does not record");
    size_t data = (size_t)(h.n_samples * h.n_channels) * sizeof(double);
    tr.data = malloc(data ? data : 1);
    if (!tr.data) return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    memcpy(tr.data, tend, data);
    tr.n_samples = tr.cap = (size_t)h.n_samples;
    return insert_done(c, p, kind, &s, &tr, err);
}

/* the vehicle-track part of a summary (everything before the harvester
 * block, and the per-car and per-place forces at the harvesters) */
static void copy_track_part(eeh_summary *dst, const eeh_summary *src)
{
    memcpy(dst, src, offsetof(eeh_summary, paf));
    memcpy(dst->eeh_force_max_at, src->eeh_force_max_at, sizeof dst->eeh_force_max_at);
    dst->n_cars = src->n_cars;
    memcpy(dst->car_force_max_at_eeh, src->car_force_max_at_eeh, sizeof dst->car_force_max_at_eeh);
    memcpy(dst->car_force_min_at_eeh, src->car_force_min_at_eeh, sizeof dst->car_force_min_at_eeh);
}

/* held: the no-EEH entry is left held in *held for the caller (release),
 * or released here if held is NULL. */
/* A companion run on a thread of its own, while the caller runs the design
 * itself (two-way: the three runs are independent). Each run is
 * deterministic, so the results are those of running them one after the
 * other; the companion store is thread-safe. Inline (before the design's
 * run) with a progress callback, or if no thread can be started. */
typedef struct comp_job {
    eeh_evaluator *ev;
    eeh_companions *cc;
    const eeh_params *p;
    const eeh_attach_ops *att; /* companion(): the kind the run mounts */
    int keep_trace;
    comp_entry *en;
    eeh_status st;
    eeh_error err;
    pthread_t th;
    int started;
} comp_job;

static void *comp_main(void *arg)
{
    comp_job *j = arg;
    j->st = companion(j->ev, j->cc, j->p, j->att, j->keep_trace, &j->en, &j->err);
    return NULL;
}

static void comp_start(comp_job *j, eeh_evaluator *ev, const eeh_params *p, const eeh_attach_ops *att, int keep_trace)
{
    memset(j, 0, sizeof *j);
    j->ev = ev;
    j->cc = ev->cc;
    j->p = p;
    j->att = att;
    j->keep_trace = keep_trace;
    /* a progress callback is not asked to be thread-safe: then one after the other */
    j->started = !ev->progress && pthread_create(&j->th, NULL, comp_main, j) == 0;
    if (!j->started) comp_main(j);
}

static eeh_status comp_join(comp_job *j, eeh_error *err)
{
    if (j->started) pthread_join(j->th, NULL);
    j->started = 0;
    if (j->st != EEH_OK && err) *err = j->err;
    return j->st;
}

static eeh_status evaluate_track(eeh_evaluator *ev, const eeh_params *p, eeh_trace *tr, eeh_summary *s,
                                 comp_entry **held, eeh_error *err)
{
    if (held) *held = NULL;
    eeh_run_plan pl; /* the whole evaluation's limits and resolution (incl. the one-way lever), up front */
    eeh_status pst = eeh_run_plan_get(p, &pl, err);
    if (pst != EEH_OK) return pst;
    const eeh_attach_ops *kind = eeh_attach_kind(p); /* the EEH's (model/attach.h) */
    if (!kind) return run_named(ev, "run", p, tr, s, err);
    comp_entry *ne = NULL, *re = NULL;
    eeh_status st;
    eeh_lever_mode lm = {NAN, NAN, NAN, NAN};
    const double *ref_cdf = NULL; /* the PAF reference's cumulative spectrum */
    if (!eeh_attach_oneway(p)) {
        /* two-way: the no-EEH run, the PAF reference (a kind with one: the
         * lever) and the design's own run at once; errors reported in the
         * order of a sequential evaluation (no-EEH, own modes, reference,
         * the run) */
        comp_job jn, jr;
        const eeh_attach_ops *ref = kind->reference;
        comp_start(&jn, ev, p, NULL, held != NULL); /* its trace only for eeh_evaluate_traces */
        if (ref) comp_start(&jr, ev, p, ref, 0);
        eeh_error err_run = {0};
        eeh_status st_run = run_named(ev, kind->run_name, p, tr, s, &err_run);
        eeh_status st_n = comp_join(&jn, err), st_r = EEH_OK;
        ne = jn.en;
        if (ref) {
            st_r = comp_join(&jr, st_n == EEH_OK ? err : NULL);
            re = jr.en;
        }
        st = st_n;
        if (st == EEH_OK && ref && kind->modes) st = kind->modes->mode1(p, &lm, err);
        if (st == EEH_OK) st = st_r;
        if (st == EEH_OK && st_run != EEH_OK) {
            st = st_run;
            *err = err_run;
        }
        if (st != EEH_OK) goto out;
        const eeh_summary *ns = &ne->s;
        eeh_harv_array_figures(p, s);
        if (!ref) { /* its own reference */
            s->paf = s->paf_rigid = 1.0;
            s->ref_vel_rms = s->tip_vel_rms;
            s->ref_power_mean = s->power_mean;
            for (int k = 0; k < s->n_eeh; k++) {
                s->eeh_paf[k] = 1.0;
                s->eeh_ref_vel_rms[k] = s->eeh_tip_vel_rms[k];
            }
            with_without(s, ns);
            goto out;
        }
        s->ref_vel_rms = re->s.tip_vel_rms;
        s->ref_power_mean = re->s.power_mean;
        ref_cdf = re->s.ref_vel_cdf;
        for (int k = 0; k < s->n_eeh && k < re->s.n_eeh; k++) s->eeh_ref_vel_rms[k] = re->s.eeh_tip_vel_rms[k];
        with_without(s, ns);
        if (re->s.contact_lost > 0) s->companion_contact_lost = re->s.contact_lost;
    } else {
        st = companion(ev, ev->cc, p, NULL, 1, &ne, err);
        if (st != EEH_OK) return st;
        const eeh_summary *ns = &ne->s;
        st = kind->modes ? kind->modes->mode1(p, &lm, err) : EEH_OK;
        if (st != EEH_OK) goto out;
        copy_track_part(s, ns);
        ref_cdf = ns->ref_vel_cdf; /* the undisturbed rail relative to the slab, the one-way reference */
        /* every harvester of the array on its own lever run, driven by the
         * rail and slab motion recorded at its place */
        double x[EEH_MAX_EEH], err_max = -INFINITY;
        int n = eeh_params_eeh_offsets(p, x);
        eeh_summary *per = malloc((size_t)n * sizeof *per);
        if (!per) {
            st = eeh_fail(err, EEH_E_NOMEM, "out of memory");
            goto out;
        }
        double steps = 0;
        for (int k = 0; k < n && st == EEH_OK; k++) {
            double F_rms = NAN, F_freq = NAN;
            eeh_summary_clear(&per[k]);
            st = eeh_oneway_run(p, &ne->tr, k, ns->window_start, ns->window_end, k == 0 ? tr : NULL, &per[k], &F_rms,
                                &F_freq, err);
            /* the rail velocity under harvester k, for its error estimate */
            double vr = k == 0 ? ns->rail_vel_rms : per[k].ref_vel_rms;
            double e = eeh_oneway_error(p, F_rms, F_freq, vr);
            err_max = k == 0 ? e : fmax(err_max, e);
            steps += per[k].steps;
        }
        if (st == EEH_OK) {
            eeh_harv_array(per, n, x, 1, s);
            s->steps = n == 1 ? per[0].steps : steps;
        }
        free(per);
        if (st != EEH_OK) goto out;
        eeh_harv_array_figures(p, s);
        s->ref_power_mean = eeh_harvester_Cl(p) * s->ref_vel_rms * s->ref_vel_rms * (n > 1 ? n : 1);
        s->oneway_error = err_max;
        s->companion_contact_lost = ns->contact_lost; /* the drive, and the track part of s */
    }
    s->lever_f1 = lm.f1;
    s->lever_zeta = lm.zeta;
    s->lever_modal_mass = lm.modal_mass;
    if (ref_cdf) {
        double f_lo, f_hi;
        eeh_lever_band(&lm, &f_lo, &f_hi);
        s->band_share = eeh_band_share(ref_cdf, f_lo, f_hi);
    }
    s->paf_rigid = kind->paf_rigid ? kind->paf_rigid(p) : NAN;
    s->paf = (s->tip_vel_rms / s->ref_vel_rms) * (s->tip_vel_rms / s->ref_vel_rms);
    for (int k = 0; k < s->n_eeh; k++)
        s->eeh_paf[k] = (s->eeh_tip_vel_rms[k] / s->eeh_ref_vel_rms[k]) * (s->eeh_tip_vel_rms[k] / s->eeh_ref_vel_rms[k]);
out:
    if (st == EEH_OK) s->energy_per_car = s->energy / (p->cars > 0 ? p->cars : 1);
    release(ev->cc, re);
    if (held && st == EEH_OK)
        *held = ne;
    else
        release(ev->cc, ne);
    return st;
}

/* dst = a copy of src (names and units are static strings, shared) */
static eeh_status trace_copy(eeh_trace *dst, const eeh_trace *src, eeh_error *err)
{
    eeh_trace_destroy(dst);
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

static eeh_status evaluate(eeh_evaluator *ev, const eeh_params *p, eeh_trace *tr, eeh_summary *s,
                           comp_entry **held, eeh_error *err)
{
    double t0 = now();
    eeh_summary_clear(s);
    if (held) *held = NULL;
    eeh_status st;
    if (p->run_kind == EEH_RUN_ANALYTIC) {
        s->analytic_f = analytic(p);
        s->analytic_q = (p->analytic_x - p->analytic_s) * (p->analytic_x - p->analytic_s);
        s->steps = 0;
        s->wall_time = 0;
        return EEH_OK;
    }
    if (p->run_kind == EEH_RUN_SHAKER)
        st = eeh_shaker_run(p, tr, s, err);
    else if (!ev)
        st = eeh_fail(err, EEH_E_INPUT, "eeh_evaluate: a track run needs an evaluator (eeh_evaluator_create)");
    else
        st = evaluate_track(ev, p, tr, s, held, err);
    s->wall_time = now() - t0;
    return st;
}

eeh_status eeh_evaluate_traces(eeh_evaluator *ev, const eeh_params *p, eeh_trace *tr, eeh_trace *tr_noeeh,
                               eeh_summary *s, eeh_error *err)
{
    if (!tr_noeeh) return evaluate(ev, p, tr, s, NULL, err);
    eeh_trace_destroy(tr_noeeh);
    comp_entry *ne = NULL;
    eeh_status st = evaluate(ev, p, tr, s, &ne, err);
    if (st == EEH_OK && ne) st = trace_copy(tr_noeeh, &ne->tr, err);
    if (ne) release(ev->cc, ne);
    return st;
}

eeh_status eeh_evaluate(eeh_evaluator *ev, const eeh_params *p, eeh_trace *tr, eeh_summary *s, eeh_error *err)
{
    return evaluate(ev, p, tr, s, NULL, err);
}

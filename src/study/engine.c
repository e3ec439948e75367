/* engine.c: evaluating designs for a study.
 *
 * One engine per study run. It owns the cache (a design vector is never
 * simulated twice: a second request waits for, or reuses, the first), the
 * journal (one line per simulation, appended and flushed as it completes,
 * read back by --resume to pre-fill the cache), the counters and the stop
 * flag. Everything mutable is behind one mutex; the simulation itself runs
 * outside it, one eeh_evaluator per worker thread. */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "eeh/io.h"
#include "study/internal.h"

struct study_engine {
    const eeh_study *st;
    eeh_study_options o;
    char command[16];
    char figure2[EEH_STUDY_NAME_LEN];
    size_t ncon; /* figures kept in g[]: the constraints, then figure2 */

    pthread_mutex_t mu;
    pthread_cond_t done;
    eeh_study_point *pts; /* ok = -1 while being simulated */
    size_t n, cap;
    size_t *slot; /* open addressing: record index + 1, 0 = empty */
    size_t nslot;

    FILE *journal;
    long seq, simulated, resumed, hits, failed;
    long started; /* new simulations begun in this run (counted when begun, so
                     stop_after holds exactly across threads) */
    int stop;
    long best; /* index of the best point so far, -1 */
    double t0, budget;
    int progress, progress_shown; /* progress: 0 none, 1 a line redrawn in place (terminal), 2 log lines */
    double last_progress; /* s, study_now() of the last progress line */
    long lines;           /* log lines written (progress 2) */
};

double study_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

uint64_t eeh_fnv1a64(const void *data, size_t n, uint64_t h)
{
    const unsigned char *p = data;
    if (h == 0) h = 14695981039346656037ULL;
    for (size_t i = 0; i < n; i++) {
        h ^= p[i];
        h *= 1099511628211ULL;
    }
    return h;
}

const eeh_study *study_engine_study(study_engine *e) { return e->st; }
size_t study_engine_ncon(study_engine *e) { return e->ncon; }

/* ---- constraints ---- */

static double con_scale(double lim) { return lim != 0 ? fabs(lim) : 1.0; }

void study_con_values(const eeh_study *st, const eeh_study_point *pt, double *g)
{
    size_t m = 0;
    for (size_t k = 0; k < st->n_con; k++) {
        const eeh_study_con *c = &st->con[k];
        double v = pt->g[k];
        if (c->has_max) g[m++] = pt->ok && isfinite(v) ? (v - c->max) / con_scale(c->max) : 1.0;
        if (c->has_min) g[m++] = pt->ok && isfinite(v) ? (c->min - v) / con_scale(c->min) : 1.0;
    }
}

double study_violation(const eeh_study *st, const eeh_study_point *pt)
{
    double g[2 * EEH_STUDY_MAX_CONS], s = 0;
    study_con_values(st, pt, g);
    size_t m = 0;
    for (size_t k = 0; k < st->n_con; k++) m += (size_t)(st->con[k].has_max + st->con[k].has_min);
    for (size_t i = 0; i < m; i++)
        if (g[i] > 0) s += g[i];
    return s;
}

int study_point_better(const eeh_study *st, const eeh_study_point *a, const eeh_study_point *b)
{
    if (a->ok != b->ok) return a->ok > b->ok;
    if (!a->ok) return 0;
    if (a->feasible != b->feasible) return a->feasible > b->feasible;
    if (!a->feasible) return study_violation(st, a) < study_violation(st, b);
    return study_F(st, a->f) < study_F(st, b->f);
}

/* ---- cache ---- */

static uint64_t xhash(const double *x, size_t n)
{
    uint64_t h = 0;
    for (size_t i = 0; i < n; i++) {
        double v = x[i] == 0 ? 0.0 : x[i]; /* -0 and +0 are one design */
        h = eeh_fnv1a64(&v, sizeof v, h);
    }
    return h;
}

static int same_x(const double *a, const double *b, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (!(a[i] == b[i])) return 0;
    return 1;
}

static long find(study_engine *e, const double *x)
{
    if (!e->nslot) return -1;
    size_t nv = e->st->n_var;
    for (size_t i = xhash(x, nv) & (e->nslot - 1);; i = (i + 1) & (e->nslot - 1)) {
        if (!e->slot[i]) return -1;
        size_t r = e->slot[i] - 1;
        if (same_x(e->pts[r].x, x, nv)) return (long)r;
    }
}

static int rehash(study_engine *e, size_t nslot)
{
    size_t *s = calloc(nslot, sizeof *s);
    if (!s) return -1;
    free(e->slot);
    e->slot = s;
    e->nslot = nslot;
    for (size_t r = 0; r < e->n; r++) {
        size_t i = xhash(e->pts[r].x, e->st->n_var) & (nslot - 1);
        while (s[i]) i = (i + 1) & (nslot - 1);
        s[i] = r + 1;
    }
    return 0;
}

/* Append a record (under the lock); returns its index or -1. */
static long insert(study_engine *e, const eeh_study_point *pt)
{
    if (e->n == e->cap) {
        size_t cap = e->cap ? 2 * e->cap : 256;
        eeh_study_point *p = realloc(e->pts, cap * sizeof *p);
        if (!p) return -1;
        e->pts = p, e->cap = cap;
    }
    e->pts[e->n++] = *pt;
    if (2 * e->n > e->nslot) {
        if (rehash(e, e->nslot ? 2 * e->nslot : 1024)) return -1;
    } else {
        size_t i = xhash(pt->x, e->st->n_var) & (e->nslot - 1);
        while (e->slot[i]) i = (i + 1) & (e->nslot - 1);
        e->slot[i] = e->n;
    }
    return (long)e->n - 1;
}

/* ---- points from summaries ---- */

static void fill_point(study_engine *e, const eeh_summary *s, eeh_study_point *pt)
{
    const eeh_study *st = e->st;
    pt->f = NAN;
    for (size_t k = 0; k < EEH_STUDY_MAX_CONS; k++) pt->g[k] = NAN;
    if (!pt->ok) {
        eeh_summary_clear(&pt->summary);
        pt->feasible = 0;
        return;
    }
    pt->summary = *s;
    eeh_summary_get(s, st->objective, &pt->f, NULL);
    for (size_t k = 0; k < st->n_con; k++) eeh_summary_get(s, st->con[k].figure, &pt->g[k], NULL);
    if (e->figure2[0]) eeh_summary_get(s, e->figure2, &pt->g[st->n_con], NULL);
    if (!isfinite(pt->f)) {
        pt->ok = 0;
        snprintf(pt->reason, sizeof pt->reason, "objective figure %s is not finite", st->objective);
    } else if (e->figure2[0] && !isfinite(pt->g[st->n_con])) {
        pt->ok = 0;
        snprintf(pt->reason, sizeof pt->reason, "figure %s is not finite", e->figure2);
    }
    pt->feasible = pt->ok && study_violation(st, pt) == 0;
    for (size_t k = 0; pt->ok && k < st->n_con; k++)
        if (!isfinite(pt->g[k])) pt->feasible = 0;
}

/* ---- journal ---- */

static void journal_header(study_engine *e)
{
    const eeh_study *st = e->st;
    size_t nf;
    const eeh_summary_info *t = eeh_summary_table(&nf);
    fprintf(e->journal, "# eeh journal v1 command=%s problem=%s hash=%016llx\n", e->command, st->name,
            (unsigned long long)st->problem_hash);
    fprintf(e->journal, "seq\tstatus");
    for (size_t i = 0; i < st->n_var; i++) fprintf(e->journal, "\tx:%s", st->var[i].key);
    for (size_t i = 0; i < nf; i++) fprintf(e->journal, "\t%s", t[i].name);
    fprintf(e->journal, "\treason\n");
    fflush(e->journal);
}

static void journal_line(study_engine *e, const eeh_study_point *pt, const eeh_summary *s)
{
    if (!e->journal) return;
    size_t nf;
    const eeh_summary_info *t = eeh_summary_table(&nf);
    fprintf(e->journal, "%ld\t%s", pt->seq, pt->ok ? "ok" : "failed");
    for (size_t i = 0; i < e->st->n_var; i++) fprintf(e->journal, "\t%.17g", pt->x[i]);
    for (size_t i = 0; i < nf; i++) {
        double v = pt->ok ? *(const double *)((const char *)s + t[i].offset) : NAN;
        fprintf(e->journal, "\t%.17g", v);
    }
    char reason[sizeof pt->reason];
    snprintf(reason, sizeof reason, "%s", pt->ok ? "" : pt->reason);
    for (char *c = reason; *c; c++)
        if (*c == '\t' || *c == '\n' || *c == '\r') *c = ' ';
    fprintf(e->journal, "\t%s\n", reason);
    fflush(e->journal);
}

/* Read a journal into the cache. Lines cut short by an interruption are
 * skipped; a journal of another problem or variable set is refused. */
static eeh_status journal_read(study_engine *e, const char *path, int *ends_nl, eeh_error *err)
{
    FILE *f = fopen(path, "r");
    *ends_nl = 1;
    if (!f) return errno == ENOENT ? EEH_OK : eeh_fail(err, EEH_E_IO, "%s: cannot read journal", path);
    const eeh_study *st = e->st;
    size_t nf;
    const eeh_summary_info *t = eeh_summary_table(&nf);
    size_t ncol = 2 + st->n_var + nf + 1;
    size_t cap = 1 << 16;
    char *line = malloc(cap);
    eeh_status rs = EEH_OK;
    int lineno = 0;
    char hash[32];
    snprintf(hash, sizeof hash, "hash=%016llx", (unsigned long long)st->problem_hash);
    while (line && fgets(line, (int)cap, f)) {
        lineno++;
        size_t len = strlen(line);
        *ends_nl = len && line[len - 1] == '\n';
        if (!*ends_nl) continue; /* cut short */
        line[--len] = '\0';
        if (lineno == 1) {
            if (strncmp(line, "# eeh journal v1", 16) || !strstr(line, hash)) {
                rs = eeh_fail(err, EEH_E_INPUT,
                              "%s:1: journal of another problem or version (want %s); remove it or run without --resume",
                              path, hash);
                break;
            }
            continue;
        }
        if (lineno == 2) {
            /* the column header must name the same variables */
            char want[4096];
            size_t off = (size_t)snprintf(want, sizeof want, "seq\tstatus");
            for (size_t i = 0; i < st->n_var && off < sizeof want; i++)
                off += (size_t)snprintf(want + off, sizeof want - off, "\tx:%s", st->var[i].key);
            if (strncmp(line, want, strlen(want))) {
                rs = eeh_fail(err, EEH_E_INPUT, "%s:2: journal has other design variables; remove it or run without --resume", path);
                break;
            }
            continue;
        }
        /* split on tabs */
        char *col[2 + EEH_STUDY_MAX_VARS + 128];
        size_t nc = 0;
        char *p = line;
        if (ncol > sizeof col / sizeof col[0]) break;
        while (nc < ncol) {
            col[nc++] = p;
            char *tab = strchr(p, '\t');
            if (!tab) break;
            *tab = '\0';
            p = tab + 1;
        }
        if (nc != ncol) continue;
        eeh_study_point pt;
        memset(&pt, 0, sizeof pt);
        eeh_summary s;
        eeh_summary_clear(&s);
        pt.seq = strtol(col[0], NULL, 10);
        pt.ok = !strcmp(col[1], "ok");
        for (size_t i = 0; i < st->n_var; i++) pt.x[i] = strtod(col[2 + i], NULL);
        for (size_t i = 0; i < nf; i++)
            *(double *)((char *)&s + t[i].offset) = strtod(col[2 + st->n_var + i], NULL);
        snprintf(pt.reason, sizeof pt.reason, "%s", col[ncol - 1]);
        fill_point(e, &s, &pt);
        if (find(e, pt.x) >= 0) continue;
        if (insert(e, &pt) < 0) {
            rs = eeh_fail(err, EEH_E_NOMEM, "out of memory");
            break;
        }
        e->resumed++;
        if (!pt.ok) e->failed++;
        if (pt.seq > e->seq) e->seq = pt.seq;
        if (e->best < 0 || study_point_better(st, &pt, &e->pts[e->best])) e->best = (long)e->n - 1;
    }
    if (!line) rs = eeh_fail(err, EEH_E_NOMEM, "out of memory");
    free(line);
    fclose(f);
    return rs;
}

/* ---- life cycle ---- */

eeh_status study_engine_create(study_engine **out, const eeh_study *st, const eeh_study_options *o,
                               const char *command, const char *figure2, double budget, eeh_error *err)
{
    study_engine *e = calloc(1, sizeof *e);
    if (!e) return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    e->st = st;
    if (o) e->o = *o;
    snprintf(e->command, sizeof e->command, "%s", command);
    if (figure2) snprintf(e->figure2, sizeof e->figure2, "%s", figure2);
    e->ncon = st->n_con + (figure2 ? 1 : 0);
    e->best = -1;
    e->budget = budget;
    e->t0 = study_now();
    e->progress = e->o.quiet ? 0 : e->o.progress ? 2 : isatty(2) ? 1 : 0;
    pthread_mutex_init(&e->mu, NULL);
    pthread_cond_init(&e->done, NULL);
    if (e->o.out_dir) {
        eeh_status s = eeh_mkdir_p(e->o.out_dir, err);
        if (s) {
            study_engine_destroy(e);
            return s;
        }
        char path[EEH_PATH_LEN + 64];
        snprintf(path, sizeof path, "%s/journal-%s.tsv", e->o.out_dir, command);
        int ends_nl = 1;
        if (e->o.resume && (s = journal_read(e, path, &ends_nl, err))) {
            study_engine_destroy(e);
            return s;
        }
        e->journal = fopen(path, e->o.resume ? "a" : "w");
        if (!e->journal) {
            study_engine_destroy(e);
            return eeh_fail(err, EEH_E_IO, "%s: cannot write journal: %s", path, strerror(errno));
        }
        if (!ends_nl) fputc('\n', e->journal);
        if (ftell(e->journal) == 0) journal_header(e);
    }
    *out = e;
    return EEH_OK;
}

static void progress_text(study_engine *e, char *buf, size_t n);

void study_engine_destroy(study_engine *e)
{
    if (!e) return;
    if (e->progress == 2 && e->lines) { /* the last word of a batch log */
        char t[256];
        pthread_mutex_lock(&e->mu);
        progress_text(e, t, sizeof t);
        pthread_mutex_unlock(&e->mu);
        fprintf(stderr, "%s: %s%s\n", e->command, e->stop ? "stopped: " : "done: ", t);
    }
    if (e->progress_shown) fputc('\n', stderr);
    if (e->journal) fclose(e->journal);
    pthread_mutex_destroy(&e->mu);
    pthread_cond_destroy(&e->done);
    free(e->pts);
    free(e->slot);
    free(e);
}

eeh_status study_worker_init(study_worker *w, study_engine *e, eeh_error *err)
{
    memset(w, 0, sizeof *w);
    w->e = e;
    if (e->o.eval) return EEH_OK;
    return eeh_evaluator_create(&w->ev, err);
}

void study_worker_free(study_worker *w)
{
    if (w->ev) eeh_evaluator_destroy(w->ev);
    w->ev = NULL;
}

int study_stopped(study_engine *e)
{
    pthread_mutex_lock(&e->mu);
    if (e->o.stop && *e->o.stop) e->stop = 1;
    int s = e->stop;
    pthread_mutex_unlock(&e->mu);
    return s;
}

double study_elapsed(study_engine *e) { return study_now() - e->t0; }

long study_engine_seq(study_engine *e)
{
    pthread_mutex_lock(&e->mu);
    long s = e->seq;
    pthread_mutex_unlock(&e->mu);
    return s;
}

eeh_study_counts study_counts(study_engine *e)
{
    pthread_mutex_lock(&e->mu);
    eeh_study_counts c = {e->simulated, e->resumed, e->hits, e->failed};
    pthread_mutex_unlock(&e->mu);
    return c;
}

static int by_seq(const void *a, const void *b)
{
    long x = ((const eeh_study_point *)a)->seq, y = ((const eeh_study_point *)b)->seq;
    return (x > y) - (x < y);
}

eeh_study_point *study_all_points(study_engine *e, size_t *n)
{
    pthread_mutex_lock(&e->mu);
    eeh_study_point *p = malloc((e->n ? e->n : 1) * sizeof *p);
    size_t m = 0;
    for (size_t i = 0; p && i < e->n; i++)
        if (e->pts[i].ok >= 0) p[m++] = e->pts[i];
    pthread_mutex_unlock(&e->mu);
    if (p) qsort(p, m, sizeof *p, by_seq);
    *n = p ? m : 0;
    return p;
}

/* "74 of 81 designs (3 cached, 0 failed), best paf = 286.4, 12.3 s, ~1 s
 * left" (scan), "53 evaluations (...)" (the searches). Under the lock. */
static void progress_text(study_engine *e, char *buf, size_t n)
{
    double el = study_now() - e->t0;
    long done = e->simulated + e->hits;
    char best[96] = "none yet";
    if (e->best >= 0 && e->pts[e->best].ok)
        snprintf(best, sizeof best, "%s = %.6g%s", e->st->objective, e->pts[e->best].f,
                 e->pts[e->best].feasible ? "" : " (infeasible)");
    char left[48] = "";
    if (e->budget > done && done > 0 && !e->stop)
        snprintf(left, sizeof left, ", ~%.0f s left", el / (double)done * (e->budget - (double)done));
    if (!strcmp(e->command, "scan"))
        snprintf(buf, n, "%ld of %.0f designs (%ld from the journal or cache, %ld failed), best %s, %.1f s%s", done,
                 e->budget, e->hits, e->failed, best, el, left);
    else
        snprintf(buf, n, "%ld evaluations (%ld cached, %ld failed), best %s, %.1f s%s", e->simulated + e->resumed,
                 e->hits, e->failed, best, el, left);
}

/* On a terminal one line redrawn in place, at most 10 times a second; with
 * --progress (batch jobs, logs) a line every 5 s, the first after the first
 * evaluation, and a last one when the engine ends. */
static void progress(study_engine *e)
{
    if (!e->progress) return;
    double now = study_now();
    if (now - e->last_progress < (e->progress == 2 ? 5.0 : 0.1) && (e->progress == 1 || e->lines)) return;
    e->last_progress = now;
    char t[256];
    progress_text(e, t, sizeof t);
    if (e->progress == 2) {
        fprintf(stderr, "%s: %s\n", e->command, t);
        e->lines++;
    } else {
        fprintf(stderr, "\r%s: %s   ", e->command, t);
        e->progress_shown = 1;
    }
}

int study_eval(study_worker *w, const double *x, eeh_study_point *pt)
{
    study_engine *e = w->e;
    const eeh_study *st = e->st;
    memset(pt, 0, sizeof *pt);
    memcpy(pt->x, x, st->n_var * sizeof *x);
    for (size_t i = 0; i < st->n_var; i++)
        if (pt->x[i] == 0) pt->x[i] = 0.0;

    pthread_mutex_lock(&e->mu);
    if (e->o.stop && *e->o.stop) e->stop = 1;
    long r = find(e, pt->x);
    if (r >= 0) {
        while (e->pts[r].ok < 0) pthread_cond_wait(&e->done, &e->mu);
        *pt = e->pts[r];
        e->hits++;
        pthread_mutex_unlock(&e->mu);
        return 0;
    }
    /* stop_after counts simulations begun, not finished: with several
     * threads, one still running is not yet in `simulated`, and counting
     * finished ones let every thread start one more (151 of 150). */
    if (e->o.stop_after > 0 && e->started >= e->o.stop_after) e->stop = 1;
    if (e->stop) {
        pthread_mutex_unlock(&e->mu);
        pt->ok = 0;
        pt->f = NAN;
        eeh_summary_clear(&pt->summary);
        snprintf(pt->reason, sizeof pt->reason, "stopped");
        return 1;
    }
    pt->ok = -1;
    pt->seq = ++e->seq;
    e->started++;
    r = insert(e, pt);
    pthread_mutex_unlock(&e->mu);

    eeh_summary s;
    eeh_summary_clear(&s);
    eeh_params p = st->base;
    eeh_error err = {0};
    eeh_status rs = EEH_OK;
    for (size_t i = 0; i < st->n_var && rs == EEH_OK; i++) rs = eeh_params_set_number(&p, st->var[i].key, pt->x[i], &err);
    if (rs == EEH_OK) rs = eeh_params_check(&p, &err);
    if (rs == EEH_OK)
        rs = e->o.eval ? e->o.eval(e->o.eval_user, &p, &s, &err) : eeh_evaluate(w->ev, &p, NULL, &s, &err);
    pt->ok = rs == EEH_OK;
    if (!pt->ok) {
        int k = snprintf(pt->reason, sizeof pt->reason, "%s: ", eeh_status_name(rs));
        if (k > 0 && (size_t)k < sizeof pt->reason) memcpy(pt->reason + k, err.msg, strnlen(err.msg, sizeof pt->reason - (size_t)k - 1));
        pt->reason[sizeof pt->reason - 1] = '\0';
    }
    fill_point(e, &s, pt);

    pthread_mutex_lock(&e->mu);
    if (r < 0) {
        /* could not cache (out of memory): still answer, count it */
        e->simulated++;
    } else {
        e->pts[r] = *pt;
        e->simulated++;
        if (!pt->ok) e->failed++;
        if (e->best < 0 || study_point_better(st, pt, &e->pts[e->best])) e->best = r;
        journal_line(e, pt, &s);
    }
    if (e->o.stop && *e->o.stop) e->stop = 1;
    progress(e);
    pthread_cond_broadcast(&e->done);
    int stop = e->stop;
    pthread_mutex_unlock(&e->mu);
    return stop;
}

/* engine.c: evaluating designs for a study.
 *
 * One engine per study run. It owns the cache (a design vector is never
 * simulated twice: a second request reuses the first), the journal (one
 * line per simulation, appended and flushed in seq order as designs
 * complete, read back by --resume to pre-fill the cache), the counters and
 * the stop flag. The simulations are jobs of the study's backend
 * (study/core/backend.h; study_eval_batch below); everything mutable here is
 * behind one mutex, taken by the backend's done callback too. */
#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "eeh/io.h"
#include "study/core/backend.h"
#include "study/core/internal.h"
#include "study/core/scenario.h"

struct study_engine {
    const eeh_study *st;
    eeh_study_options o;
    char command[24];
    char figure2[EEH_STUDY_NAME_LEN];
    size_t ncon; /* figures kept in g[]: the constraints, then figure2 */

    pthread_mutex_t mu;
    eeh_study_point *pts; /* every design evaluated (cache records, in seq order) */
    size_t n, cap;
    size_t *slot; /* open addressing: record index + 1, 0 = empty */
    size_t nslot;

    int jfd;          /* journal, O_APPEND; -1 = none */
    int jver;         /* its format: 3 (new journals), or 2 (a v2 journal resumed: continued as v2) */
    char jpath[EEH_PATH_LEN + 64];
    off_t jsize;      /* bytes of whole records in it */
    struct jbuf_s { char *p; size_t n, cap; int oom; } jb; /* record being formatted */
    int jfailed;      /* a journal write failed: jerr, the study stops */
    eeh_error jerr;
    long journal_bad; /* records skipped on resume */
    long seq, simulated, resumed, hits, failed;
    long asked; /* highest seq answered to a caller (study_engine_seq_asked) */
    long started; /* new simulations begun in this run (counted when begun, so
                     stop_after holds exactly across threads) */
    int stop;
    long best; /* index of the best point so far, -1 */
    long watched; /* designs done when o.watch was last called */
    double t0, budget;
    int planned; /* study_engine_planned: budget is the exact count of a design list (progress: "N of M designs") */
    study_progress pg;

    study_backend_ref bref; /* the backend: the options' (o->backend) or one of the engine's own */
    study_backend_tally tally0; /* the backend's tally when the engine began (study_counts: what it did since) */
    int job_flags;        /* STUDY_JOB_TWO_WAY if this engine's study is two-way */
    study_scen *sc;       /* the scenarios (scenario.c) */
    eeh_summary *best_per; /* per-scenario summaries of pts[best_per_r] (n_scen), or NULL */
    long best_per_r;      /* -1: none */

    /* a calibration's engine (study_engine_create_cal): a design is its
     * targets' jobs; a record holds the fitted values (tv, nt per record),
     * pt.f the cost, pt.feasible whether every run kept contact and met the
     * [constraint]s (pt.reason why not) */
    study_cal_spec cal;
    size_t nt;            /* targets (0: not a calibration) */
    double *tv;           /* cap x nt fitted values, target's unit (NAN if failed) */
    long runs, infeasible; /* model runs of new designs; infeasible designs (new or resumed) */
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

/* the engine's order of points: a calibration's (feasible first, then the
 * lower cost), else study_point_better */
static int point_better(const study_engine *e, const eeh_study_point *a, const eeh_study_point *b)
{
    if (!e->nt) return study_point_better(e->st, a, b);
    if (a->ok != b->ok) return a->ok > b->ok;
    if (!a->ok) return 0;
    if (a->feasible != b->feasible) return a->feasible > b->feasible;
    return a->f < b->f;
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

/* Append a record (under the lock), with a calibration's fitted values tv
 * (nt; NULL otherwise); returns its index or -1. */
static long insert(study_engine *e, const eeh_study_point *pt, const double *tv)
{
    if (e->n == e->cap) {
        size_t cap = e->cap ? 2 * e->cap : 256;
        eeh_study_point *p = realloc(e->pts, cap * sizeof *p);
        if (!p) return -1;
        e->pts = p;
        if (e->nt) {
            double *q = realloc(e->tv, cap * e->nt * sizeof *q);
            if (!q) return -1;
            e->tv = q;
        }
        e->cap = cap;
    }
    if (e->nt) memcpy(e->tv + e->n * e->nt, tv, e->nt * sizeof *tv);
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
    pt->valid = pt->ok && eeh_summary_valid(s);
    if (pt->ok && !pt->valid && st->invalid == EEH_INVALID_FAIL) {
        pt->ok = 0;
        snprintf(pt->reason, sizeof pt->reason, "invalid run ([study] invalid = fail): contact lost in the window");
    }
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
    pt->feasible = pt->ok && study_violation(st, pt) == 0 && (pt->valid || st->invalid == EEH_INVALID_ACCEPT);
    for (size_t k = 0; pt->ok && k < st->n_con; k++)
        if (!isfinite(pt->g[k])) pt->feasible = 0;
}

/* A calibration's point from its fitted values tv (pt->ok, pt->feasible
 * and pt->reason set by the caller): pt->f = the cost; a cost that is not
 * finite fails the design. */
static void cal_fill(study_engine *e, eeh_study_point *pt, const double *tv)
{
    eeh_summary_clear(&pt->summary);
    for (size_t k = 0; k < EEH_STUDY_MAX_CONS; k++) pt->g[k] = NAN;
    pt->f = NAN;
    if (pt->ok) pt->f = e->cal.cost(e->cal.jobs.own, tv);
    if (pt->ok && !isfinite(pt->f)) {
        pt->ok = 0;
        snprintf(pt->reason, sizeof pt->reason, "a residual is not finite (scale = log with a fitted value <= 0)");
    }
    if (!pt->ok) pt->feasible = 0;
    pt->valid = pt->feasible;
}

/* ---- journal ----
 *
 * Format v3 (docs/study-format.md, "Journal"):
 *   line 1   # eeh journal v3 command=C problem=NAME hash=HHHHHHHHHHHHHHHH
 *   line 2   seq, status, x:KEY..., every summary figure but wall_time, reason, fnv1a64
 *   records  SEQ  ok|failed  X...  FIGURES...  REASON  CCCCCCCCCCCCCCCC
 * tab-separated, where C (16 lowercase hex digits) is eeh_fnv1a64 of the
 * record's bytes before its last tab. Every column is a result of the
 * design (the wall time of its evaluation is a fact of the run, not of the
 * design, and is left out), so the journal of a study is the same byte for
 * byte from run to run, whatever the backend. Format v2 (eeh before this)
 * had the summary's wall_time column too; a v2 journal is resumed as such
 * and continued in v2. A record is formatted in memory and
 * appended with one write(2) on an O_APPEND descriptor, so a crash cuts at
 * most the record being written (dropped on resume); a write error removes
 * the partial record again (ftruncate) and stops the study with the error.
 * On resume every record is checked (exact column count, numbers that parse
 * completely, finite design values, no overflow, the checksum, a design not
 * already journaled); a bad one is counted, reported and skipped.
 *
 * A calibration's journal (study_engine_create_cal) is v3 with the
 * targets' fitted values where a study has the summary figures:
 *   line 2   seq, status, x:KEY..., t:TARGET..., reason, fnv1a64
 *   records  SEQ  ok|infeasible|failed  X...  FITTED...  REASON  CCCCCCCCCCCCCCCC
 * (infeasible: evaluated, but a run lost contact or broke a [constraint];
 * REASON says which). The cost is recomputed from the fitted values on
 * resume. The v1 journal of eeh calibrate before this is refused. */

typedef struct jbuf_s jbuf;

static void jb_printf(jbuf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void jb_printf(jbuf *b, const char *fmt, ...)
{
    while (!b->oom) {
        size_t room = b->cap - b->n;
        va_list ap;
        va_start(ap, fmt);
        int k = vsnprintf(b->p ? b->p + b->n : NULL, b->p ? room : 0, fmt, ap);
        va_end(ap);
        if (k < 0) break;
        if (b->p && (size_t)k < room) {
            b->n += (size_t)k;
            return;
        }
        size_t cap = b->cap ? b->cap : 1024;
        while (cap - b->n <= (size_t)k) cap *= 2;
        char *q = realloc(b->p, cap);
        if (!q) break;
        b->p = q, b->cap = cap;
    }
    b->oom = 1;
}

/* Is summary figure f a column of a journal of format ver? */
static int journal_has(int ver, const eeh_summary_info *f) { return ver < 3 || f->offset != offsetof(eeh_summary, wall_time); }

static void journal_header_text(const study_engine *e, int ver, jbuf *b)
{
    const eeh_study *st = e->st;
    size_t nf;
    const eeh_summary_info *t = eeh_summary_table(&nf);
    jb_printf(b, "# eeh journal v%d command=%s problem=%s hash=%016llx\n", ver, e->command, st->name,
              (unsigned long long)st->problem_hash);
    jb_printf(b, "seq\tstatus");
    for (size_t i = 0; i < st->n_var; i++) jb_printf(b, "\tx:%s", st->var[i].key);
    for (size_t k = 0; k < e->nt; k++) jb_printf(b, "\tt:%s", e->cal.name[k]);
    for (size_t i = 0; i < nf && !e->nt; i++)
        if (journal_has(ver, &t[i])) jb_printf(b, "\t%s", t[i].name);
    jb_printf(b, "\treason\tfnv1a64\n");
}

static void journal_record(const study_engine *e, const eeh_study_point *pt, const eeh_summary *s, const double *tv,
                           jbuf *b)
{
    size_t nf;
    const eeh_summary_info *t = eeh_summary_table(&nf);
    size_t start = b->n;
    jb_printf(b, "%ld\t%s", pt->seq, !pt->ok ? "failed" : e->nt && !pt->feasible ? "infeasible" : "ok");
    for (size_t i = 0; i < e->st->n_var; i++) jb_printf(b, "\t%.17g", pt->x[i]);
    for (size_t k = 0; k < e->nt; k++) jb_printf(b, "\t%.17g", tv[k]);
    for (size_t i = 0; i < nf && !e->nt; i++) {
        if (!journal_has(e->jver, &t[i])) continue;
        double v = pt->ok ? *(const double *)((const char *)s + t[i].offset) : NAN;
        jb_printf(b, "\t%.17g", v);
    }
    char reason[sizeof pt->reason];
    snprintf(reason, sizeof reason, "%s", pt->ok && (pt->feasible || !e->nt) ? "" : pt->reason);
    for (char *c = reason; *c; c++)
        if (*c == '\t' || *c == '\n' || *c == '\r') *c = ' ';
    jb_printf(b, "\t%s", reason);
    if (b->oom) return;
    jb_printf(b, "\t%016llx\n", (unsigned long long)eeh_fnv1a64(b->p + start, b->n - start, 0));
}

static int write_all(int fd, const char *p, size_t n)
{
    while (n) {
        ssize_t k = write(fd, p, n);
        if (k < 0 && errno == EINTR) continue;
        if (k <= 0) {
            if (k == 0) errno = EIO;
            return -1;
        }
        p += k, n -= (size_t)k;
    }
    return 0;
}

/* Append one record (under the lock). A failure stops the study. */
static void journal_line(study_engine *e, const eeh_study_point *pt, const eeh_summary *s, const double *tv)
{
    if (e->jfd < 0 || e->jfailed) return;
    e->jb.n = 0;
    journal_record(e, pt, s, tv, &e->jb);
    if (e->jb.oom) {
        eeh_fail(&e->jerr, EEH_E_NOMEM, "%s: out of memory writing the journal; study stopped", e->jpath);
    } else if (write_all(e->jfd, e->jb.p, e->jb.n)) {
        int en = errno;
        /* drop a partial record, so the journal stays a sequence of whole records */
        if (ftruncate(e->jfd, e->jsize)) { /* the checksum catches what is left */ }
        eeh_fail(&e->jerr, EEH_E_IO, "%s: cannot write journal: %s; study stopped (--resume continues from the last record written)",
                 e->jpath, strerror(en));
    } else {
        e->jsize += (off_t)e->jb.n;
        return;
    }
    e->jfailed = 1;
    e->stop = 1;
}

/* A complete number: no leading space, no trailing bytes, no overflow;
 * finite if asked (design values), NaN/inf spelt out allowed otherwise. */
static int parse_num(const char *c, int finite, double *v)
{
    if (!*c || isspace((unsigned char)*c)) return -1;
    char *end;
    errno = 0;
    double x = strtod(c, &end);
    if (*end || (errno == ERANGE && isinf(x)) || (finite && !isfinite(x))) return -1;
    *v = x;
    return 0;
}

/* Parse one record (n bytes, no newline) into pt and s; 0 = good, else
 * why says what is wrong. */
static int record_parse(study_engine *e, const char *rec, size_t n, char **line, size_t *lcap, char **col,
                        eeh_study_point *pt, eeh_summary *s, double *tv, char *why, size_t nwhy)
{
    const eeh_study *st = e->st;
    size_t nf;
    const eeh_summary_info *t = eeh_summary_table(&nf);
    size_t nfj = e->nt; /* the figures (a calibration: the fitted values) in the journal's columns */
    for (size_t i = 0; i < nf && !e->nt; i++) nfj += journal_has(e->jver, &t[i]);
    size_t ncol = 2 + st->n_var + nfj + 2;
    if (memchr(rec, '\0', n)) return snprintf(why, nwhy, "a NUL byte"), -1;
    if (n + 1 > *lcap) {
        char *q = realloc(*line, n + 1);
        if (!q) return snprintf(why, nwhy, "out of memory"), -1;
        *line = q, *lcap = n + 1;
    }
    char *p = *line;
    memcpy(p, rec, n);
    p[n] = '\0';
    size_t nc = 0;
    for (;;) {
        if (nc == ncol) return snprintf(why, nwhy, "more than %zu columns", ncol), -1;
        col[nc++] = p;
        char *tab = strchr(p, '\t');
        if (!tab) break;
        *tab = '\0';
        p = tab + 1;
    }
    if (nc != ncol) return snprintf(why, nwhy, "%zu columns, want %zu", nc, ncol), -1;
    memset(pt, 0, sizeof *pt);
    char *end;
    errno = 0;
    long seq = strtol(col[0], &end, 10);
    if (!isdigit((unsigned char)col[0][0]) || *end || errno || seq < 1 || seq > LONG_MAX / 2)
        return snprintf(why, nwhy, "seq '%.20s' is not a positive integer", col[0]), -1;
    pt->seq = seq;
    if (!strcmp(col[1], "ok")) pt->ok = pt->feasible = 1;
    else if (e->nt && !strcmp(col[1], "infeasible")) pt->ok = 1;
    else if (strcmp(col[1], "failed"))
        return snprintf(why, nwhy, "status '%.20s' is not %s", col[1], e->nt ? "ok|infeasible|failed" : "ok|failed"), -1;
    for (size_t i = 0; i < st->n_var; i++)
        if (parse_num(col[2 + i], 1, &pt->x[i]))
            return snprintf(why, nwhy, "x:%s = '%.24s' is not a finite number", st->var[i].key, col[2 + i]), -1;
    for (size_t k = 0; k < e->nt; k++)
        if (parse_num(col[2 + st->n_var + k], 0, &tv[k]))
            return snprintf(why, nwhy, "t:%.40s = '%.24s' is not a number", e->cal.name[k], col[2 + st->n_var + k]), -1;
    eeh_summary_clear(s); /* a figure the journal does not hold (v3: wall_time) is NAN */
    for (size_t i = 0, c = 2 + st->n_var; i < nf && !e->nt; i++) {
        if (!journal_has(e->jver, &t[i])) continue;
        if (parse_num(col[c], 0, (double *)((char *)s + t[i].offset)))
            return snprintf(why, nwhy, "%s = '%.24s' is not a number", t[i].name, col[c]), -1;
        c++;
    }
    const char *ck = col[ncol - 1];
    uint64_t want = eeh_fnv1a64(rec, (size_t)(ck - 1 - *line), 0), got = 0;
    size_t k = 0;
    for (; k < 16 && ((ck[k] >= '0' && ck[k] <= '9') || (ck[k] >= 'a' && ck[k] <= 'f')); k++)
        got = got << 4 | (uint64_t)(ck[k] <= '9' ? ck[k] - '0' : ck[k] - 'a' + 10);
    if (k != 16 || ck[16] || got != want) return snprintf(why, nwhy, "checksum mismatch"), -1;
    snprintf(pt->reason, sizeof pt->reason, "%s", col[ncol - 2]);
    return 0;
}

eeh_status study_journal_parse(study_engine *e, const char *name, const char *buf, size_t len, study_journal_scan *js,
                               eeh_error *err)
{
    const eeh_study *st = e->st;
    memset(js, 0, sizeof *js);
    e->jver = 3;
    jbuf h = {0}, h2 = {0};
    journal_header_text(e, 3, &h);
    journal_header_text(e, 2, &h2); /* a journal of eeh before v3: resumed and continued as v2 */
    if (h.oom || h2.oom) {
        free(h.p), free(h2.p);
        return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    }
    int v2 = !e->nt; /* a calibration's journal was never v2 */
    if ((len < h.n && !memcmp(buf, h.p, len)) || (v2 && len < h2.n && !memcmp(buf, h2.p, len))) {
        /* empty, or cut inside the header: start afresh (v3) */
        js->cut = len > 0;
        js->cut_line = 1;
        free(h.p), free(h2.p);
        return EEH_OK;
    }
    if (v2 && len >= h2.n && !memcmp(buf, h2.p, h2.n)) {
        e->jver = 2;
        free(h.p);
        h = h2;
    } else {
        free(h2.p);
    }
    if (len < h.n || memcmp(buf, h.p, h.n)) {
        size_t l1 = (size_t)(strchr(h.p, '\n') - h.p) + 1;
        /* line 1 of a v2 journal: "v2" where v3 has "v3" (byte 15), the rest alike */
        int l1_v2 = v2 && len >= l1 && !memcmp(buf, h.p, 15) && buf[15] == '2' && !memcmp(buf + 16, h.p + 16, l1 - 16);
        eeh_status s;
        if (len >= 16 && !memcmp(buf, "# eeh journal v1", 16))
            s = eeh_fail(err, EEH_E_INPUT,
                         "%s:1: journal of an older eeh (v1, without per-record checksums) cannot be resumed; remove it "
                         "or run without --resume",
                         name);
        else if (!v2 && len >= 16 && !memcmp(buf, "# eeh journal v2", 16))
            s = eeh_fail(err, EEH_E_INPUT, "%s:1: a v2 journal is a study's, not a calibration's (want 'eeh journal v3 "
                                           "command=%s'); remove it or run without --resume", name, e->command);
        else if ((len < l1 || memcmp(buf, h.p, l1)) && !l1_v2)
            s = eeh_fail(err, EEH_E_INPUT,
                         "%s:1: journal of another problem, command or version (want 'eeh journal v3 command=%s', "
                         "hash=%016llx); remove it or run without --resume",
                         name, e->command, (unsigned long long)st->problem_hash);
        else
            s = eeh_fail(err, EEH_E_INPUT,
                         "%s:2: journal has other columns (design variables, or summary figures of another eeh); "
                         "remove it or run without --resume",
                         name);
        free(h.p);
        return s;
    }
    free(h.p);
    size_t nf;
    eeh_summary_table(&nf);
    char **col = malloc((2 + st->n_var + nf + e->nt + 2) * sizeof *col);
    char *line = NULL;
    size_t lcap = 0;
    if (!col) return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    eeh_status rs = EEH_OK;
    size_t pos = js->keep = h.n;
    for (long lineno = 3; pos < len; lineno++) {
        const char *nl = memchr(buf + pos, '\n', len - pos);
        if (!nl) {
            js->cut = 1; /* the last record, cut short by a crash: dropped */
            js->cut_line = lineno;
            break;
        }
        eeh_study_point pt;
        eeh_summary s;
        double tv[EEH_CAL_MAX_TARGETS];
        char why[96];
        int bad = record_parse(e, buf + pos, (size_t)(nl - (buf + pos)), &line, &lcap, col, &pt, &s, tv, why, sizeof why);
        js->keep = pos = (size_t)(nl - buf) + 1;
        if (!bad && e->nt) {
            int was_ok = pt.ok;
            cal_fill(e, &pt, tv);
            if (was_ok && !pt.ok) snprintf(why, sizeof why, "fitted values without a finite cost in a record not 'failed'"), bad = 1;
        } else if (!bad) {
            fill_point(e, &s, &pt);
        }
        if (!bad) {
            long r = find(e, pt.x);
            if (r >= 0) {
                snprintf(why, sizeof why, "design already journaled (evaluation %ld)", e->pts[r].seq);
                bad = 1;
            }
        }
        if (bad) {
            if (!js->bad++) {
                js->first_bad = lineno;
                snprintf(js->why, sizeof js->why, "%s", why);
            }
            continue;
        }
        if (insert(e, &pt, tv) < 0) {
            rs = eeh_fail(err, EEH_E_NOMEM, "out of memory");
            break;
        }
        e->resumed++;
        if (!pt.ok) e->failed++;
        else if (e->nt && !pt.feasible) e->infeasible++;
        if (pt.seq > e->seq) e->seq = pt.seq;
        if (e->best < 0 || point_better(e, &pt, &e->pts[e->best])) e->best = (long)e->n - 1;
    }
    free(line);
    free(col);
    return rs;
}

/* Open DIR/journal-COMMAND.tsv: read it into the cache first with --resume
 * (dropping a cut last record from the file), else start it afresh. */
static eeh_status journal_open(study_engine *e, eeh_error *err)
{
    if ((size_t)snprintf(e->jpath, sizeof e->jpath, "%s/journal-%s.tsv", e->o.out_dir, e->command) >= sizeof e->jpath)
        return eeh_fail(err, EEH_E_IO, "%.60s...: path too long", e->o.out_dir);
    int flags = O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC;
    study_journal_scan js = {0};
    if (e->o.resume) {
        char *data = NULL;
        size_t n = 0;
        eeh_status s = study_read_file(e->jpath, &data, &n, err);
        if (s && errno != ENOENT) return eeh_fail(err, s, "%s: cannot read journal: %s", e->jpath, strerror(errno));
        if (!s) {
            s = study_journal_parse(e, e->jpath, data, n, &js, err);
            free(data);
            if (s) return s;
        }
        e->journal_bad = js.bad + (js.cut && js.keep > 0);
        if (!e->o.quiet && js.bad)
            fprintf(stderr, "eeh: %s:%ld: %s; %ld bad journal record(s) skipped (re-simulated if the study needs them)\n",
                    e->jpath, js.first_bad, js.why, js.bad);
        if (!e->o.quiet && js.cut && js.keep > 0)
            fprintf(stderr, "eeh: %s:%ld: last journal record cut short (interrupted run); dropped\n", e->jpath, js.cut_line);
    } else {
        flags |= O_TRUNC;
    }
    e->jfd = open(e->jpath, flags, 0666);
    if (e->jfd < 0) return eeh_fail(err, EEH_E_IO, "%s: cannot write journal: %s", e->jpath, strerror(errno));
    struct stat sb;
    if (fstat(e->jfd, &sb)) return eeh_fail(err, EEH_E_IO, "%s: cannot write journal: %s", e->jpath, strerror(errno));
    if (S_ISREG(sb.st_mode) && sb.st_size > (off_t)js.keep && ftruncate(e->jfd, (off_t)js.keep))
        return eeh_fail(err, EEH_E_IO, "%s: cannot drop the cut last record: %s", e->jpath, strerror(errno));
    e->jsize = (off_t)js.keep;
    if (js.keep == 0) {
        jbuf h = {0};
        journal_header_text(e, e->jver, &h);
        int bad = h.oom || write_all(e->jfd, h.p, h.n);
        int en = h.oom ? ENOMEM : errno;
        if (!bad) e->jsize = (off_t)h.n;
        free(h.p);
        if (bad) return eeh_fail(err, EEH_E_IO, "%s: cannot write journal: %s", e->jpath, strerror(en));
    }
    return EEH_OK;
}

eeh_status study_engine_error(study_engine *e, eeh_error *err)
{
    pthread_mutex_lock(&e->mu);
    eeh_status s = e->jfailed ? e->jerr.status : EEH_OK;
    if (s && err) *err = e->jerr;
    pthread_mutex_unlock(&e->mu);
    return s;
}

/* ---- the output folder's lock ---- */

eeh_status study_run_locked(const eeh_study *st, const eeh_study_options *o, eeh_study_result *r, eeh_error *err,
                            study_run_fn run)
{
    study_lock lk;
    eeh_status rs = study_vars_effective(st, err);
    if (rs) return rs;
    rs = study_lock_out(&lk, o, err);
    if (rs) return rs;
    eeh_study_options oo = {0};
    if (o) oo = *o;
    study_backend_ref bref;
    rs = study_backend_acquire(&bref, st, NULL, &oo, err); /* one pool for the study */
    oo.backend = bref.b;
    if (!oo.companions && bref.runner) oo.companions = study_runner_companions(bref.runner);
    if (!rs) rs = run(st, &oo, r, err);
    study_backend_release(&bref);
    study_unlock_out(&lk, rs);
    if (rs) eeh_study_result_destroy(r); /* on error nothing is left to free */
    return rs;
}

eeh_status study_lock_out(study_lock *l, const eeh_study_options *o, eeh_error *err)
{
    l->fd = -1;
    l->created[0] = '\0';
    if (!o || !o->out_dir) return EEH_OK;
    if ((size_t)snprintf(l->path, sizeof l->path, "%s/.eeh-lock", o->out_dir) >= sizeof l->path ||
        strlen(o->out_dir) >= sizeof l->dir)
        return eeh_fail(err, EEH_E_IO, "%.60s...: path too long", o->out_dir);
    snprintf(l->dir, sizeof l->dir, "%s", o->out_dir);
    /* the outermost folder of out_dir that does not exist yet: a study that
     * fails leaves no folder it created (if it is still empty) */
    struct stat sb;
    if (stat(l->dir, &sb)) {
        char p[sizeof l->dir];
        snprintf(p, sizeof p, "%s", l->dir);
        snprintf(l->created, sizeof l->created, "%s", p);
        for (char *sl; (sl = strrchr(p, '/')) && sl != p;) {
            *sl = '\0';
            if (!stat(p, &sb)) break;
            snprintf(l->created, sizeof l->created, "%s", p);
        }
    }
    eeh_status s = eeh_mkdir_p(o->out_dir, err);
    if (s) return s;
    for (int attempt = 0; attempt < 100; attempt++) {
        int fd = open(l->path, O_RDWR | O_CREAT | O_CLOEXEC, 0666);
        if (fd < 0) return eeh_fail(err, EEH_E_IO, "%s: cannot create the lock file: %s", l->path, strerror(errno));
        if (flock(fd, LOCK_EX | LOCK_NB)) {
            int en = errno;
            char pid[24] = "";
            ssize_t k = en == EWOULDBLOCK ? read(fd, pid, sizeof pid - 1) : 0;
            pid[k > 0 ? k : 0] = '\0';
            pid[strcspn(pid, "\n")] = '\0';
            close(fd);
            if (en == EWOULDBLOCK)
                return eeh_fail(err, EEH_E_IO,
                                "%s: output folder in use by another eeh study (pid %s, lock %s); wait for it to end or "
                                "choose another --out",
                                o->out_dir, pid[0] ? pid : "unknown", l->path);
            return eeh_fail(err, EEH_E_IO, "%s: cannot lock: %s", l->path, strerror(en));
        }
        /* the holder before us may have removed the file after we opened it:
         * then our lock is on a stale inode; take the new file */
        struct stat a, b;
        if (fstat(fd, &a) == 0 && stat(l->path, &b) == 0 && a.st_dev == b.st_dev && a.st_ino == b.st_ino) {
            char pid[24];
            int k = snprintf(pid, sizeof pid, "%ld\n", (long)getpid());
            if (ftruncate(fd, 0) == 0 && write_all(fd, pid, (size_t)k) == 0) { /* informative only */ }
            l->fd = fd;
            return EEH_OK;
        }
        close(fd);
    }
    return eeh_fail(err, EEH_E_IO, "%s: cannot lock (the lock file keeps changing)", l->path);
}

void study_unlock_out(study_lock *l, eeh_status outcome)
{
    if (l->fd < 0) return;
    unlink(l->path); /* while still holding it: a waiter re-checks the inode */
    close(l->fd);
    l->fd = -1;
    if (outcome == EEH_OK || !l->created[0]) return;
    /* failed: remove the folders this study created, innermost first, while empty */
    size_t top = strlen(l->created);
    for (char *sl; rmdir(l->dir) == 0 && strlen(l->dir) > top && (sl = strrchr(l->dir, '/'));) *sl = '\0';
}

/* ---- life cycle ---- */

static eeh_status engine_new(study_engine **out, const eeh_study *st, const eeh_study_options *o, const char *command,
                             const char *figure2, double budget, const study_cal_spec *cal, eeh_error *err)
{
    study_engine *e = calloc(1, sizeof *e);
    if (!e) return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    e->st = st;
    e->jfd = -1;
    e->jver = 3;
    if (o) e->o = *o;
    if (cal) {
        e->cal = *cal;
        e->nt = cal->n;
        e->o.companions = NULL; /* the engine's own pool keeps the companion runs of its designs' targets */
    }
    snprintf(e->command, sizeof e->command, "%s", command);
    if (figure2) snprintf(e->figure2, sizeof e->figure2, "%s", figure2);
    e->ncon = st->n_con + (figure2 ? 1 : 0);
    e->best = -1;
    e->budget = budget;
    e->t0 = study_now();
    study_progress_init(&e->pg, &e->o);
    pthread_mutex_init(&e->mu, NULL);
    e->best_per_r = -1;
    eeh_status cs = study_backend_acquire(&e->bref, st, cal ? &cal->jobs : NULL, &e->o, err);
    if (cs == EEH_OK) {
        e->tally0 = e->bref.b->tally;
        e->job_flags = st->base.coupling == EEH_COUPLING_TWO_WAY ? STUDY_JOB_TWO_WAY : 0;
        cs = study_scen_create(&e->sc, st, e->o.eval, e->o.eval_user, err);
    }
    if (cs == EEH_OK && st->n_scen && !(e->best_per = calloc(st->n_scen, sizeof *e->best_per)))
        cs = eeh_fail(err, EEH_E_NOMEM, "out of memory");
    if (cs) {
        study_engine_destroy(e);
        return cs;
    }
    /* one dry build of the model first: an input error of the problem (a bad
     * irregularity CSV, ...) is the problem's error, as `eeh simulate` gives
     * it, not a failure of every design */
    eeh_status s = e->o.eval ? EEH_OK : eeh_run_check(&st->base, err);
    for (size_t j = 0; !s && !e->o.eval && j < st->n_scen; j++) {
        eeh_params q; /* and each scenario's model, with the base values of the design variables */
        s = study_scen_params(e->sc, j, &st->base, &q, err);
        if (!s) s = eeh_run_check(&q, err);
        if (s) eeh_error_prefix(err, "%s:%d: [scenario %s]: ", st->path[0] ? st->path : "(built-in problem)",
                                st->scen[j].line, st->scen[j].name);
    }
    if (!s && e->o.out_dir) s = eeh_mkdir_p(e->o.out_dir, err);
    if (!s && e->o.out_dir) s = journal_open(e, err);
    if (s) {
        study_engine_destroy(e);
        return s;
    }
    *out = e;
    return EEH_OK;
}

eeh_status study_engine_create(study_engine **out, const eeh_study *st, const eeh_study_options *o,
                               const char *command, const char *figure2, double budget, eeh_error *err)
{
    if (st->n_targets)
        return eeh_fail(err, EEH_E_INPUT, "%s: a calibration problem ([target NAME] sections): run `eeh calibrate %s`",
                        st->path[0] ? st->path : st->name, st->path[0] ? st->path : st->name);
    return engine_new(out, st, o, command, figure2, budget, NULL, err);
}

void study_engine_planned(study_engine *e) { e->planned = 1; }

eeh_status study_engine_create_cal(study_engine **out, const eeh_study *st, const eeh_study_options *o,
                                   const char *command, const study_cal_spec *cal, eeh_error *err)
{
    if (cal->n < 1 || cal->n > EEH_CAL_MAX_TARGETS || !cal->cost)
        return eeh_fail(err, EEH_E_INPUT, "internal: a calibration engine needs 1..%d targets and a cost", EEH_CAL_MAX_TARGETS);
    return engine_new(out, st, o, command, NULL, 0, cal, err);
}

void study_engine_cal_counts(study_engine *e, long *runs, long *infeasible)
{
    pthread_mutex_lock(&e->mu);
    *runs = e->runs, *infeasible = e->infeasible;
    pthread_mutex_unlock(&e->mu);
}

size_t study_engine_cal_all(study_engine *e, eeh_study_point **pts, double **tv)
{
    pthread_mutex_lock(&e->mu);
    size_t n = e->n;
    *pts = malloc((n ? n : 1) * sizeof **pts);
    *tv = malloc((n ? n : 1) * (e->nt ? e->nt : 1) * sizeof **tv);
    if (*pts && *tv) {
        if (n) memcpy(*pts, e->pts, n * sizeof **pts);
        if (n && e->nt) memcpy(*tv, e->tv, n * e->nt * sizeof **tv);
    } else {
        free(*pts), free(*tv);
        *pts = NULL, *tv = NULL;
        n = 0;
    }
    pthread_mutex_unlock(&e->mu);
    return n; /* record order = seq order: the journal's, then the new designs' */
}

static void progress_text(study_engine *e, char *buf, size_t n);

void study_engine_destroy(study_engine *e)
{
    if (!e) return;
    char t[256];
    const char *last = NULL;
    if (study_progress_wants_last(&e->pg)) { /* the last word of a batch log */
        pthread_mutex_lock(&e->mu);
        progress_text(e, t, sizeof t);
        pthread_mutex_unlock(&e->mu);
        last = t;
    }
    study_progress_end(&e->pg, e->command, e->stop, last);
    if (e->jfd >= 0) close(e->jfd);
    free(e->jb.p);
    pthread_mutex_destroy(&e->mu);
    study_scen_destroy(e->sc);
    study_backend_release(&e->bref);
    free(e->best_per);
    free(e->pts);
    free(e->tv);
    free(e->slot);
    free(e);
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

long study_engine_seq_asked(study_engine *e)
{
    pthread_mutex_lock(&e->mu);
    long s = e->asked;
    pthread_mutex_unlock(&e->mu);
    return s;
}

eeh_study_counts study_counts(study_engine *e)
{
    pthread_mutex_lock(&e->mu);
    eeh_study_counts c = {0};
    c.simulated = e->simulated, c.resumed = e->resumed, c.cache_hits = e->hits, c.failed = e->failed;
    c.journal_bad = e->journal_bad;
    pthread_mutex_unlock(&e->mu);
    study_backend_count(e->bref.b, &e->tally0, &c);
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
 * left" (a planned list: study_engine_planned), "53 evaluations (...)"
 * (the searches). Under the lock. */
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
    if (e->nt) {
        char cb[64] = "none yet";
        if (e->best >= 0 && e->pts[e->best].ok)
            snprintf(cb, sizeof cb, "%.6g%s", e->pts[e->best].f, e->pts[e->best].feasible ? "" : " (infeasible)");
        snprintf(buf, n, "%ld designs (%ld cached, %ld failed, %ld infeasible), %ld runs, best cost %s, %.1f s",
                 e->simulated + e->resumed, e->hits, e->failed, e->infeasible, e->runs, cb, el);
    } else if (e->planned)
        snprintf(buf, n, "%ld of %.0f designs (%ld from the journal or cache, %ld failed), best %s, %.1f s%s", done,
                 e->budget, e->hits, e->failed, best, el, left);
    else
        snprintf(buf, n, "%ld evaluations (%ld cached, %ld failed), best %s, %.1f s%s", e->simulated + e->resumed,
                 e->hits, e->failed, best, el, left);
}

void study_progress_init(study_progress *p, const eeh_study_options *o)
{
    memset(p, 0, sizeof *p);
    p->mode = o->quiet ? 0 : o->progress ? 2 : isatty(2) ? 1 : 0;
}

int study_progress_due(study_progress *p)
{
    if (!p->mode) return 0;
    double now = study_now();
    if (now - p->last < (p->mode == 2 ? 5.0 : 0.1) && (p->mode == 1 || p->lines)) return 0;
    p->last = now;
    return 1;
}

void study_progress_show(study_progress *p, const char *command, const char *text)
{
    if (p->mode == 2) {
        fprintf(stderr, "%s: %s\n", command, text);
        p->lines++;
    } else {
        fprintf(stderr, "\r%s: %s   ", command, text);
        p->shown = 1;
    }
}

int study_progress_wants_last(const study_progress *p) { return p->mode == 2 && p->lines; }

void study_progress_end(const study_progress *p, const char *command, int stopped, const char *text)
{
    if (text) fprintf(stderr, "%s: %s%s\n", command, stopped ? "stopped: " : "done: ", text);
    if (p->shown) fputc('\n', stderr);
}

/* The study's progress line (study_progress). */
static void progress(study_engine *e)
{
    long done = e->simulated + e->hits;
    if (e->o.watch && done != e->watched) { /* the caller's watch (eeh_study_options.watch) */
        e->watched = done;
        double best = e->best >= 0 && e->pts[e->best].ok ? e->pts[e->best].f : NAN;
        if (e->o.watch(e->o.watch_user, done, best)) e->stop = 1;
    }
    if (!study_progress_due(&e->pg)) return;
    char t[256];
    progress_text(e, t, sizeof t);
    study_progress_show(&e->pg, e->command, t);
}

/* ---- evaluating designs on the backend ----
 *
 * study_eval_batch takes the designs in order: a design in the cache (or
 * earlier in the batch) is a hit; each new one gets the next seq number
 * and its jobs (one per scenario, or one), and the jobs of a chunk of new
 * designs go to the backend as one batch. As jobs finish (any order) a
 * design whose jobs are all done is reduced into its point; designs enter
 * the cache, the best point and the journal in seq order, so neither the
 * journal nor any count depends on which worker ran what, or when. */

typedef struct batch_design {
    size_t first, n_jobs, left; /* its jobs in the chunk */
    eeh_study_point pt;
    double tv[EEH_CAL_MAX_TARGETS]; /* a calibration: the fitted values */
    long runs;                      /* a calibration: model runs of its jobs */
    int complete, flushed;
    long rec;                   /* cache record once flushed (-1: could not cache) */
} batch_design;

typedef struct batch {
    study_engine *e;
    study_job *jobs;
    study_result *res;
    batch_design *d;
    size_t nd, next_flush;
    eeh_summary *per; /* n_scen: scratch of the reduction (under e->mu) */
} batch;

/* The point of a design whose jobs are done: the scenarios reduced in
 * scenario order, the first failure (by scenario) its reason. Under e->mu. */
static void design_finish(batch *b, batch_design *d)
{
    study_engine *e = b->e;
    const eeh_study *st = e->st;
    eeh_study_point *pt = &d->pt;
    eeh_summary s;
    eeh_summary_clear(&s);
    const study_result *res = b->res + d->first;
    if (e->nt) {
        /* a calibration: the targets' values; the first failure, else the
         * first infeasible run (by target), is the reason */
        for (size_t k = 0; k < e->nt; k++) d->tv[k] = NAN;
        pt->ok = d->n_jobs > 0;
        pt->feasible = pt->ok;
        for (size_t k = 0; k < d->n_jobs; k++) {
            const study_result *q = &res[k];
            d->tv[k] = q->status ? NAN : q->value;
            d->runs += q->runs;
            if (q->status && pt->ok) {
                pt->ok = 0;
                snprintf(pt->reason, sizeof pt->reason, "target %.30s: %.16s: %.90s", e->cal.name[k],
                         eeh_status_name(q->status), q->msg);
            }
            if (!q->status && q->infeasible[0] && pt->ok && pt->feasible) {
                pt->feasible = 0;
                snprintf(pt->reason, sizeof pt->reason, "infeasible: target %.30s: %.100s", e->cal.name[k], q->infeasible);
            }
        }
        if (d->n_jobs) cal_fill(e, pt, d->tv);
        d->complete = 1;
        return;
    }
    size_t bad = d->n_jobs;
    for (size_t j = 0; j < d->n_jobs && bad == d->n_jobs; j++)
        if (res[j].status != EEH_OK) bad = j;
    if (bad < d->n_jobs) {
        pt->ok = 0;
        int k = snprintf(pt->reason, sizeof pt->reason, "%s: %s%s%s", eeh_status_name(res[bad].status),
                         st->n_scen ? "scenario " : "", st->n_scen ? st->scen[bad].name : "", st->n_scen ? ": " : "");
        if (k > 0 && (size_t)k < sizeof pt->reason)
            memcpy(pt->reason + k, res[bad].msg, strnlen(res[bad].msg, sizeof pt->reason - (size_t)k - 1));
        pt->reason[sizeof pt->reason - 1] = '\0';
    } else if (d->n_jobs) {
        pt->ok = 1;
        if (st->n_scen) {
            for (size_t j = 0; j < st->n_scen; j++) b->per[j] = res[j].summary;
            study_scen_reduce(st, b->per, &s);
        } else {
            s = res[0].summary;
        }
    }
    fill_point(e, &s, pt);
    d->complete = 1;
}

/* Design d into the cache, the counts, the best point and the journal. Under e->mu. */
static void design_flush(batch *b, batch_design *d)
{
    study_engine *e = b->e;
    const eeh_study *st = e->st;
    d->flushed = 1;
    d->rec = insert(e, &d->pt, d->tv);
    e->simulated++;
    e->runs += d->runs;
    if (d->rec < 0) return; /* could not cache (out of memory): still answered, counted */
    if (!d->pt.ok) e->failed++;
    else if (e->nt && !d->pt.feasible) e->infeasible++;
    if (e->best < 0 || point_better(e, &d->pt, &e->pts[e->best])) {
        e->best = d->rec;
        if (st->n_scen && d->pt.ok) {
            for (size_t j = 0; j < st->n_scen; j++) e->best_per[j] = b->res[d->first + j].summary;
            e->best_per_r = d->rec;
        }
    }
    journal_line(e, &d->pt, &d->pt.summary, d->tv);
}

static void batch_flush(batch *b)
{
    while (b->next_flush < b->nd && b->d[b->next_flush].complete) design_flush(b, &b->d[b->next_flush++]);
}

/* The backend's done callback: job i finished. */
static int batch_done(void *user, size_t i, const study_result *res)
{
    (void)res;
    batch *b = user;
    study_engine *e = b->e;
    pthread_mutex_lock(&e->mu);
    size_t lo = 0, hi = b->nd; /* the design of job i: first <= i < first + n_jobs */
    while (hi - lo > 1) {
        size_t m = (lo + hi) / 2;
        if (b->d[m].first <= i) lo = m;
        else hi = m;
    }
    while (b->d[lo].n_jobs == 0 || i >= b->d[lo].first + b->d[lo].n_jobs) lo++; /* skip designs without jobs */
    batch_design *d = &b->d[lo];
    if (--d->left == 0) {
        design_finish(b, d);
        batch_flush(b);
    }
    if (e->o.stop && *e->o.stop) e->stop = 1;
    progress(e);
    int stop = e->stop;
    pthread_mutex_unlock(&e->mu);
    return stop;
}

/* A design the study asked for but did not evaluate (a stop): no seq. */
static void stopped_point(eeh_study_point *pt)
{
    pt->seq = 0;
    pt->ok = 0;
    pt->f = NAN;
    eeh_summary_clear(&pt->summary);
    snprintf(pt->reason, sizeof pt->reason, "stopped");
}

/* Designs of a chunk. The end of a chunk is a barrier: the workers that
 * are done wait for the last jobs (about half a job each), so a chunk of J
 * jobs on w workers loses about w / (2 J) of the time; 128 jobs per worker
 * (at least 256) keep that near 0.4 %, and bound the memory of one batch
 * (a job and its result: ~4.5 kB) to ~0.6 MB per worker, at most 16384
 * jobs. The journal is in seq order whatever the chunk. */
static size_t chunk_designs(study_engine *e)
{
    size_t w = (size_t)study_backend_workers(e->bref.b), per_design = e->nt ? e->nt : e->st->n_scen ? e->st->n_scen : 1;
    size_t jobs = w * 128 > 256 ? w * 128 : 256;
    if (jobs > 16384) jobs = 16384;
    return jobs / per_design > 0 ? jobs / per_design : 1;
}

/* One chunk: xs[0..n) into pts[0..n) (a calibration's fitted values into
 * tv[0..n x nt) if not NULL). Returns the stop flag. */
static int eval_chunk(study_engine *e, const double *xs, size_t n, eeh_study_point *pts, double *tv, eeh_error *berr)
{
    const eeh_study *st = e->st;
    size_t nv = st->n_var, nt = e->nt, per_design = nt ? nt : st->n_scen ? st->n_scen : 1;
    if (tv)
        for (size_t i = 0; i < n * nt; i++) tv[i] = NAN;
    batch b;
    memset(&b, 0, sizeof b);
    b.e = e;
    b.d = calloc(n, sizeof *b.d);
    long *from = malloc(n * sizeof *from); /* >= 0: design index in b.d; -1: cache record in pts; -2 stopped */
    b.jobs = malloc(n * per_design * sizeof *b.jobs);
    b.res = malloc(n * per_design * sizeof *b.res);
    b.per = st->n_scen ? malloc(st->n_scen * sizeof *b.per) : NULL;
    if (!b.d || !from || !b.jobs || !b.res || (st->n_scen && !b.per)) {
        free(b.d), free(from), free(b.jobs), free(b.res), free(b.per);
        eeh_fail(berr, EEH_E_NOMEM, "out of memory");
        for (size_t i = 0; i < n; i++) {
            memset(&pts[i], 0, sizeof pts[i]);
            memcpy(pts[i].x, xs + i * nv, nv * sizeof *xs);
            stopped_point(&pts[i]);
        }
        pthread_mutex_lock(&e->mu);
        e->stop = 1;
        pthread_mutex_unlock(&e->mu);
        return 1;
    }
    size_t nj = 0;
    int limit = 0; /* stop_after reached: the designs begun so far run, the study stops after them */
    pthread_mutex_lock(&e->mu);
    for (size_t i = 0; i < n; i++) {
        eeh_study_point *pt = &pts[i];
        memset(pt, 0, sizeof *pt);
        memcpy(pt->x, xs + i * nv, nv * sizeof *xs);
        for (size_t v = 0; v < nv; v++)
            if (pt->x[v] == 0) pt->x[v] = 0.0;
        if (e->o.stop && *e->o.stop) e->stop = 1;
        long r = find(e, pt->x);
        if (r >= 0) {
            *pt = e->pts[r];
            if (tv && nt) memcpy(tv + i * nt, e->tv + (size_t)r * nt, nt * sizeof *tv);
            e->hits++;
            from[i] = -1;
            continue;
        }
        long dup = -1;
        for (size_t k = 0; k < b.nd && dup < 0; k++)
            if (same_x(b.d[k].pt.x, pt->x, nv)) dup = (long)k;
        if (dup >= 0) {
            e->hits++;
            from[i] = dup;
            continue;
        }
        /* stop_after counts simulations begun, so it holds exactly */
        if (e->o.stop_after > 0 && e->started >= e->o.stop_after) limit = 1;
        if (e->stop || limit) {
            stopped_point(pt);
            from[i] = -2;
            continue;
        }
        batch_design *d = &b.d[b.nd];
        from[i] = (long)b.nd++;
        d->pt = *pt;
        d->pt.ok = -1;
        d->pt.seq = ++e->seq;
        e->started++;
        /* the design's parameters, checked here: a bad design fails without a job */
        eeh_params p = st->base;
        eeh_error perr = {0};
        eeh_status rs = EEH_OK;
        for (size_t v = 0; v < nv && rs == EEH_OK; v++) rs = eeh_params_set_number(&p, st->var[v].key, pt->x[v], &perr);
        if (rs == EEH_OK) rs = eeh_params_check(&p, &perr);
        d->first = nj;
        if (rs != EEH_OK) {
            d->pt.ok = 0;
            int k = snprintf(d->pt.reason, sizeof d->pt.reason, "%s: ", eeh_status_name(rs));
            if (k > 0 && (size_t)k < sizeof d->pt.reason)
                memcpy(d->pt.reason + k, perr.msg, strnlen(perr.msg, sizeof d->pt.reason - (size_t)k - 1));
            d->pt.reason[sizeof d->pt.reason - 1] = '\0';
            for (size_t k = 0; k < nt; k++) d->tv[k] = NAN;
            if (nt) cal_fill(e, &d->pt, d->tv);
            else fill_point(e, NULL, &d->pt);
            d->complete = 1;
            continue;
        }
        d->n_jobs = d->left = per_design;
        for (size_t j = 0; j < per_design; j++) {
            study_job *jb = &b.jobs[nj++];
            memset(jb, 0, sizeof *jb);
            jb->kind = nt ? STUDY_JOB_TARGET : st->n_scen ? STUDY_JOB_SCENARIO : STUDY_JOB_DESIGN;
            jb->index = nt || st->n_scen ? (int)j : 0;
            jb->flags = e->job_flags;
            jb->n_var = (int)nv;
            memcpy(jb->x, pt->x, nv * sizeof *xs);
        }
    }
    batch_flush(&b); /* leading designs that failed without a job */
    pthread_mutex_unlock(&e->mu);

    eeh_status rs = nj ? study_backend_run(e->bref.b, b.jobs, nj, b.res, batch_done, &b, berr) : EEH_OK;

    pthread_mutex_lock(&e->mu);
    if (limit) e->stop = 1;
    if (rs != EEH_OK) {
        e->stop = 1;
        if (!e->jfailed) e->jfailed = 1, e->jerr = *berr; /* the backend's failure is the study's error */
    }
    /* Designs cancelled by a stop are not evaluated, cached nor journaled,
     * and neither is any design after the first of them, even if it
     * finished (a backend may finish jobs out of order: MPI): the journal
     * then holds exactly the first records of the uninterrupted run, and
     * the seq numbers of the dropped designs are given back, so --resume
     * asks for the rest under the seq numbers the uninterrupted run gives
     * them and the resumed journal is the uninterrupted one, record for
     * record. (A thread pool starts jobs in order and every started job
     * finishes: nothing that ran is dropped there.) */
    int cut = 0;
    for (size_t k = 0; k < b.nd; k++) {
        batch_design *d = &b.d[k];
        if (d->flushed) continue;
        if (!cut && !d->complete && d->left == 0) design_finish(&b, d);
        if (!cut && d->complete) {
            design_flush(&b, d);
            continue;
        }
        if (!cut) e->seq = d->pt.seq - 1, cut = 1;
        stopped_point(&d->pt);
        e->stop = 1;
    }
    for (size_t i = 0; i < n; i++)
        if (from[i] >= 0) {
            batch_design *d = &b.d[from[i]];
            double x[EEH_STUDY_MAX_VARS];
            memcpy(x, pts[i].x, nv * sizeof *x);
            pts[i] = d->pt;
            if (!d->flushed) memcpy(pts[i].x, x, nv * sizeof *x);
            else if (tv && nt) memcpy(tv + i * nt, d->tv, nt * sizeof *tv);
        }
    if (e->o.stop && *e->o.stop) e->stop = 1;
    progress(e);
    int stop = e->stop;
    pthread_mutex_unlock(&e->mu);
    free(b.d), free(from), free(b.jobs), free(b.res), free(b.per);
    return stop;
}

int study_eval_fits(study_engine *e, const double *xs, size_t n, eeh_study_point *pts, double *tv)
{
    size_t nv = e->st->n_var, c = chunk_designs(e);
    eeh_error berr = {0};
    int stop = 0;
    for (size_t i = 0; i < n; i += c)
        stop = eval_chunk(e, xs + i * nv, n - i < c ? n - i : c, pts + i, tv ? tv + i * e->nt : NULL, &berr);
    pthread_mutex_lock(&e->mu);
    for (size_t i = 0; i < n; i++)
        if (pts[i].seq > e->asked) e->asked = pts[i].seq;
    pthread_mutex_unlock(&e->mu);
    return stop;
}

int study_eval_batch(study_engine *e, const double *xs, size_t n, eeh_study_point *pts)
{
    return study_eval_fits(e, xs, n, pts, NULL);
}

int study_eval_one(study_engine *e, const double *x, eeh_study_point *pt) { return study_eval_batch(e, x, 1, pt); }

/* ---- scenarios (scenario.c) ---- */

size_t study_companions_bound(const eeh_study *st)
{
    /* every scenario's no-EEH and reference runs, plus the base problem's,
     * plus slack for threads varying other keys */
    return 2 * (st->n_scen + 1) + 4 * (size_t)(st->threads > 0 ? st->threads : 1);
}

eeh_status study_engine_scenarios_at(study_engine *e, const double *x, eeh_summary *per, eeh_error *err)
{
    const eeh_study *st = e->st;
    pthread_mutex_lock(&e->mu);
    int have = e->best_per_r >= 0 && same_x(e->pts[e->best_per_r].x, x, st->n_var);
    if (have) memcpy(per, e->best_per, st->n_scen * sizeof *per);
    pthread_mutex_unlock(&e->mu);
    if (have) return EEH_OK;
    eeh_params p = st->base;
    eeh_status rs = EEH_OK;
    for (size_t i = 0; i < st->n_var && rs == EEH_OK; i++) rs = eeh_params_set_number(&p, st->var[i].key, x[i], err);
    if (rs == EEH_OK) rs = eeh_params_check(&p, err);
    if (rs) return rs;
    study_job *jobs = calloc(st->n_scen, sizeof *jobs);
    study_result *res = malloc(st->n_scen * sizeof *res);
    if (!jobs || !res) {
        free(jobs), free(res);
        return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    }
    for (size_t j = 0; j < st->n_scen; j++) {
        jobs[j].kind = STUDY_JOB_SCENARIO, jobs[j].index = (int)j, jobs[j].flags = e->job_flags;
        jobs[j].n_var = (int)st->n_var;
        memcpy(jobs[j].x, x, st->n_var * sizeof *x);
    }
    rs = study_backend_run(e->bref.b, jobs, st->n_scen, res, NULL, NULL, err);
    for (size_t j = 0; j < st->n_scen && rs == EEH_OK; j++) {
        if (res[j].status != EEH_OK) {
            rs = eeh_fail(err, res[j].status, "scenario %s: %s", st->scen[j].name, res[j].msg);
            break;
        }
        per[j] = res[j].summary;
    }
    free(jobs), free(res);
    return rs;
}

/* ---- results of the studies on an engine (optimize, scan, pareto) ---- */

void eeh_study_result_destroy(eeh_study_result *r)
{
    free(r->points);
    free(r->all);
    free(r->scen_best);
    free(r->scen_nominal);
    r->scen_best = r->scen_nominal = NULL;
    r->points = r->all = NULL;
    r->n_points = r->n_all = 0;
}

/* *out = the n_scen summaries at x (new array) */
eeh_status study_scenarios_new(study_engine *e, const eeh_study *st, const double *x, eeh_summary **out,
                               eeh_error *err)
{
    free(*out);
    *out = calloc(st->n_scen, sizeof **out);
    if (!*out) return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    eeh_status rs = study_engine_scenarios_at(e, x, *out, err);
    if (rs) {
        free(*out);
        *out = NULL;
    }
    return rs;
}

/* A study in which nothing succeeded has no optimum to report: the error
 * gives the first failure's reason instead of a report of NaNs. */
eeh_status study_no_success(const eeh_study *st, const eeh_study_result *r, eeh_error *err)
{
    const eeh_study_point *f = NULL;
    for (size_t i = 0; i < r->n_all && !f; i++)
        if (!r->all[i].ok) f = &r->all[i];
    return eeh_fail(err, EEH_E_SOLVER, "%s: no successful evaluation (%ld failed%s%.0ld%s%s); no report written",
                    st->path[0] ? st->path : "(built-in problem)", r->counts.failed, f ? "; the first, evaluation " : "",
                    f ? f->seq : 0L, f ? ": " : "", f ? f->reason : "");
}

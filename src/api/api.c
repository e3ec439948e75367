/* api.c: the stable, key-based entry points of eeh/api.h over the rest of
 * the library (problem reader, registry, evaluator, studies, JSON writers).
 * Nothing here computes anything of its own. */
#define _XOPEN_SOURCE 700 /* nftw */
#include <errno.h>
#include <pthread.h>
#include <ftw.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "eeh/api.h"
#include "eeh/evaluate.h"
#include "eeh/io.h"
#include "eeh/problem.h"
#include "eeh/report.h"
#include "eeh/study.h"
#include "report/json.h"
#include "study/study.h"

void eeh_free(void *p) { free(p); }

struct eeh_case {
    char *path;        /* problem file, NULL = built in */
    eeh_problem pb;    /* what eeh_case_simulate runs: file + assignments */
    char **sets;       /* "key=value" assignments in order (re-applied to a study's base); one per
                          parameter: a later assignment of the same parameter (or an alias of it)
                          replaces the earlier one, moved to the end (the same values) */
    const eeh_param_info **set_param; /* the parameter each of sets assigns */
    size_t n_sets, cap_sets;
    volatile sig_atomic_t stop; /* eeh_case_interrupt: the running study's stop flag */
    /* A case is used by one call at a time; a second call from another
     * thread while a study or simulation runs is refused ("case is busy"),
     * and eeh_case_destroy then interrupts the run and leaves the freeing to
     * it (issue 20, item 13). Under mu. */
    pthread_mutex_t mu;
    int busy;    /* a call is using the case */
    int closing; /* eeh_case_destroy came while busy: the running call frees the case */
    eeh_watch_fn watch;          /* eeh_case_watch */
    void *watch_user;
};

void eeh_case_watch(eeh_case *c, eeh_watch_fn fn, void *user)
{
    pthread_mutex_lock(&c->mu); /* a running study read its watch when it began */
    c->watch = fn;
    c->watch_user = user;
    pthread_mutex_unlock(&c->mu);
}

void eeh_case_interrupt(eeh_case *c)
{
    if (c) c->stop = 1;
}

static void case_free(eeh_case *c)
{
    for (size_t i = 0; i < c->n_sets; i++) free(c->sets[i]);
    free(c->sets);
    free(c->set_param);
    eeh_problem_destroy(&c->pb);
    free(c->path);
    pthread_mutex_destroy(&c->mu);
    free(c);
}

/* Take the case for one call (EEH_E_INPUT "case is busy" if another thread
 * has it); case_leave gives it back, and frees it if it was closed meanwhile. */
static eeh_status case_enter(const eeh_case *cc, eeh_error *err)
{
    eeh_case *c = (eeh_case *)cc; /* the lock is not the value: const for the readers */
    pthread_mutex_lock(&c->mu);
    int busy = c->busy || c->closing;
    if (!busy) c->busy = 1;
    pthread_mutex_unlock(&c->mu);
    if (busy)
        return eeh_fail(err, EEH_E_INPUT,
                        "case is busy: another thread is running a study or simulation on it (wait for it, or stop it "
                        "with eeh_case_interrupt)");
    return EEH_OK;
}

static void case_leave(const eeh_case *cc)
{
    eeh_case *c = (eeh_case *)cc;
    pthread_mutex_lock(&c->mu);
    c->busy = 0;
    int closing = c->closing;
    pthread_mutex_unlock(&c->mu);
    if (closing) case_free(c);
}

eeh_status eeh_case_create(eeh_case **out, const char *problem, eeh_error *err)
{
    *out = NULL;
    eeh_case *c = calloc(1, sizeof *c);
    if (!c || (problem && !(c->path = strdup(problem)))) {
        free(c);
        return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    }
    pthread_mutex_init(&c->mu, NULL);
    eeh_problem_create(&c->pb);
    eeh_status st = problem ? eeh_problem_read(&c->pb, problem, err) : EEH_OK;
    if (st) {
        eeh_case_destroy(c);
        return st;
    }
    *out = c;
    return EEH_OK;
}

void eeh_case_destroy(eeh_case *c)
{
    if (!c) return;
    pthread_mutex_lock(&c->mu);
    int busy = c->busy;
    if (busy) {
        c->closing = 1; /* the running call frees it (case_leave) */
        c->stop = 1;
    }
    pthread_mutex_unlock(&c->mu);
    if (!busy) case_free(c);
}

/* A message of the command line's --set path in the library's terms: no
 * "--set " in front ("KEY=VALUE: ..."), the registry named by the function
 * that lists it instead of the command `eeh keys`. */
static void library_terms(eeh_error *err)
{
    if (!err) return;
    char *m = err->msg;
    if (!strncmp(m, "--set ", 6)) memmove(m, m + 6, strlen(m + 6) + 1);
    static const char *const cmd[] = {"(run `eeh keys` for the list)", "(see `eeh keys`)"};
    const char *lib = "(eeh_keys_json lists the keys)";
    for (size_t k = 0; k < sizeof cmd / sizeof cmd[0]; k++) {
        char *p = strstr(m, cmd[k]);
        if (!p) continue;
        size_t tail = strlen(p + strlen(cmd[k]));
        if ((size_t)(p - m) + strlen(lib) + tail >= sizeof err->msg) continue;
        memmove(p + strlen(lib), p + strlen(cmd[k]), tail + 1);
        memcpy(p, lib, strlen(lib));
    }
}

/* Apply "key=value" to the simulation's parameters (eeh_problem_set: the
 * `--set` path) and remember it for studies. */
static eeh_status case_assign(eeh_case *c, const char *key, const char *value, eeh_error *err)
{
    if (!key || !value) return eeh_fail(err, EEH_E_INPUT, "a key and a value are needed");
    size_t n = strlen(key) + strlen(value) + 2;
    char *a = malloc(n);
    if (!a) return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    snprintf(a, n, "%s=%s", key, value);
    if (strchr(key, '=')) {
        free(a);
        return eeh_fail(err, EEH_E_INPUT, "key '%s': a key has no '='", key);
    }
    const eeh_param_info *in = eeh_param_find(key); /* NULL: eeh_problem_set refuses it */
    eeh_status st = eeh_problem_set(&c->pb, a, err);
    if (st) library_terms(err);
    if (st == EEH_OK && c->n_sets == c->cap_sets) {
        size_t cap = c->cap_sets ? 2 * c->cap_sets : 8;
        char **s = realloc(c->sets, cap * sizeof *s);
        if (s) c->sets = s;
        const eeh_param_info **q = s ? realloc(c->set_param, cap * sizeof *q) : NULL;
        if (q) c->set_param = q;
        if (!s || !q) st = eeh_fail(err, EEH_E_NOMEM, "out of memory");
        else c->cap_sets = cap;
    }
    if (st) {
        free(a);
        return st;
    }
    /* the parameter's earlier assignment (its key or an alias) is replaced:
     * removed, and this one appended (applying the list in order gives the
     * same values; the list stays one entry per parameter) */
    size_t k = 0;
    for (size_t i = 0; i < c->n_sets; i++) {
        if (in && c->set_param[i] == in) {
            free(c->sets[i]);
            continue;
        }
        c->sets[k] = c->sets[i], c->set_param[k] = c->set_param[i];
        k++;
    }
    c->n_sets = k;
    c->set_param[c->n_sets] = in;
    c->sets[c->n_sets++] = a;
    return EEH_OK;
}

eeh_status eeh_case_set(eeh_case *c, const char *key, const char *value, eeh_error *err)
{
    eeh_status st = case_enter(c, err);
    if (st) return st;
    st = case_assign(c, key, value, err);
    case_leave(c);
    return st;
}

static eeh_status case_set_number(eeh_case *c, const char *key, double value, eeh_error *err)
{
    const eeh_param_info *in = key ? eeh_param_find(key) : NULL;
    if (in && in->type == EEH_PT_ENUM) {
        /* an enum by index: as its name, so studies see the same text */
        int k = (int)value, n = 0;
        while (in->names[n]) n++;
        if ((double)k != value || k < 0 || k >= n) {
            char range[256];
            eeh_param_range_text(in, range, sizeof range);
            return eeh_fail(err, EEH_E_INPUT, "%s = %.17g: index of one of %s (0..%d)", key, value, range, n - 1);
        }
        return case_assign(c, key, in->names[k], err);
    }
    if (in && (in->type == EEH_PT_PATH || in->type == EEH_PT_LIST))
        return eeh_fail(err, EEH_E_INPUT, "%s: a %s, not a number", key, in->type == EEH_PT_PATH ? "path" : "list");
    char buf[40];
    snprintf(buf, sizeof buf, "%.17g", value);
    return case_assign(c, key, buf, err);
}

eeh_status eeh_case_set_number(eeh_case *c, const char *key, double value, eeh_error *err)
{
    eeh_status st = case_enter(c, err);
    if (st) return st;
    st = case_set_number(c, key, value, err);
    case_leave(c);
    return st;
}

eeh_status eeh_case_get_number(const eeh_case *c, const char *key, double *value, eeh_error *err)
{
    eeh_status st = case_enter(c, err);
    if (st) return st;
    st = eeh_params_get_number(&c->pb.params, key, value, err);
    case_leave(c);
    if (st) library_terms(err);
    return st;
}

eeh_status eeh_case_get(const eeh_case *c, const char *key, char **value, eeh_error *err)
{
    *value = NULL;
    const eeh_param_info *in = key ? eeh_param_find(key) : NULL;
    if (!in) return eeh_fail(err, EEH_E_INPUT, "unknown key '%s' (eeh_keys_json lists the keys)", key ? key : "(null)");
    eeh_status st = case_enter(c, err);
    if (st) return st;
    char buf[EEH_PATH_LEN + 32];
    double v;
    if (eeh_param_alias_find(key)) {
        /* an alias in its own unit, as eeh_case_get_number gives it (vehicle.speed_kmh: 180, not the 50 m/s) */
        st = eeh_params_get_number(&c->pb.params, key, &v, err);
        case_leave(c);
        if (st) return st;
        snprintf(buf, sizeof buf, "%.10g", v);
    } else {
        eeh_params_format(&c->pb.params, in, buf, sizeof buf);
        case_leave(c);
    }
    if (!(*value = strdup(buf))) return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    return EEH_OK;
}

/* j as text (EEH_JSON_FLAGS, no final newline); steals the reference. */
static eeh_status dump(json_t *j, char **json, eeh_error *err)
{
    *json = j ? json_dumps(j, EEH_JSON_FLAGS) : NULL;
    json_decref(j);
    if (!*json) return eeh_fail(err, EEH_E_NOMEM, "out of memory building JSON");
    return EEH_OK;
}

eeh_status eeh_case_params_json(const eeh_case *c, char **json, eeh_error *err)
{
    *json = NULL;
    eeh_status st = case_enter(c, err);
    if (st) return st;
    json_t *j = eeh_params_json(&c->pb.params);
    case_leave(c);
    return dump(j, json, err);
}

static eeh_status join(char *path, size_t n, const char *dir, const char *name, eeh_error *err)
{
    if ((size_t)snprintf(path, n, "%s/%s", dir, name) >= n)
        return eeh_fail(err, EEH_E_INPUT, "%.60s...: path too long", dir);
    return EEH_OK;
}

static eeh_status write_run(const char *dir, const eeh_trace *tr, const json_t *doc, eeh_error *err)
{
    char path[EEH_IO_PATH_MAX];
    eeh_commit g;
    FILE *fp;
    eeh_status st;
    eeh_commit_begin(&g);
    if ((st = join(path, sizeof path, dir, "trace.csv", err)) || (st = eeh_commit_open(&g, path, &fp, err)) ||
        (st = eeh_trace_write_csv(fp, tr, err)) || (st = join(path, sizeof path, dir, "summary.json", err)) ||
        (st = eeh_commit_open(&g, path, &fp, err)) || (st = eeh_json_write(fp, doc, err))) {
        eeh_commit_abort(&g);
        return st;
    }
    return eeh_commit_finish(&g, err);
}

static eeh_status case_simulate(eeh_case *c, const char *out_dir, char **json, eeh_error *err);

/* The simulation of the case with its companion runs: the summary in *s,
 * the trace in *tr if tr is not NULL. */
static eeh_status case_run(eeh_case *c, eeh_trace *tr, eeh_summary *s, eeh_error *err)
{
    eeh_summary_clear(s);
    eeh_status st = eeh_params_check(&c->pb.params, err);
    if (st) return st;
    eeh_evaluator *ev = NULL;
    st = eeh_evaluator_create(&ev, err);
    if (st == EEH_OK) st = eeh_evaluate(ev, &c->pb.params, tr, s, err);
    eeh_evaluator_destroy(ev);
    return st;
}

static json_t *case_summary_json(const eeh_case *c, const eeh_summary *s)
{
    eeh_report_info info = {c->pb.name, c->pb.path, eeh_problem_estimate_note(&c->pb)};
    return eeh_summary_json(&c->pb.params, s, &info);
}

eeh_status eeh_case_simulate(eeh_case *c, const char *out_dir, char **json, eeh_error *err)
{
    *json = NULL;
    eeh_status st = case_enter(c, err);
    if (st) return st;
    st = case_simulate(c, out_dir, json, err);
    case_leave(c);
    return st;
}

static eeh_status case_simulate(eeh_case *c, const char *out_dir, char **json, eeh_error *err)
{
    eeh_trace tr = {0};
    eeh_summary s;
    eeh_status st = case_run(c, out_dir ? &tr : NULL, &s, err);
    json_t *doc = NULL;
    if (st == EEH_OK && !(doc = case_summary_json(c, &s)))
        st = eeh_fail(err, EEH_E_NOMEM, "out of memory building the summary");
    if (st == EEH_OK && out_dir) st = write_run(out_dir, &tr, doc, err);
    eeh_trace_destroy(&tr);
    if (st) {
        json_decref(doc);
        return st;
    }
    return dump(doc, json, err);
}

static int rm_entry(const char *path, const struct stat *sb, int flag, struct FTW *ftw)
{
    (void)sb;
    (void)flag;
    (void)ftw;
    return remove(path) == 0 ? 0 : -1;
}

static eeh_status read_text(const char *path, char **text, eeh_error *err)
{
    *text = NULL;
    FILE *f = fopen(path, "rb");
    if (!f) return eeh_fail(err, EEH_E_IO, "%s: cannot read the report: %s", path, strerror(errno));
    size_t n = 0, cap = 1 << 16;
    char *b = malloc(cap);
    while (b) {
        n += fread(b + n, 1, cap - n - 1, f);
        if (n < cap - 1) break;
        char *nb = realloc(b, 2 * cap);
        if (!nb) {
            free(b);
            b = NULL;
        } else {
            b = nb;
            cap *= 2;
        }
    }
    int bad = ferror(f);
    fclose(f);
    if (!b) return eeh_fail(err, EEH_E_NOMEM, "out of memory reading %s", path);
    if (bad) {
        free(b);
        return eeh_fail(err, EEH_E_IO, "%s: read error", path);
    }
    while (n > 0 && (b[n - 1] == '\n' || b[n - 1] == '\r')) n--;
    b[n] = '\0';
    *text = b;
    return EEH_OK;
}

static eeh_status case_study(eeh_case *c, const char *command, const char *out_dir, int resume, char **json,
                             eeh_error *err);

eeh_status eeh_case_study(eeh_case *c, const char *command, const char *out_dir, int resume, char **json,
                          eeh_error *err)
{
    *json = NULL;
    eeh_status st = case_enter(c, err);
    if (st) return st;
    st = case_study(c, command, out_dir, resume, json, err);
    case_leave(c);
    return st;
}

static eeh_status case_study(eeh_case *c, const char *command, const char *out_dir, int resume, char **json,
                             eeh_error *err)
{
    /* every study kind, through the kinds table (src/study/study.c) */
    const eeh_study_kind *k = eeh_study_kind_find(command);
    if (!k) {
        char kinds[128];
        eeh_study_kind_list(kinds, sizeof kinds);
        return eeh_fail(err, EEH_E_INPUT, "study '%s': one of %s", command ? command : "(null)", kinds);
    }
    /* as the command line: only optimize has a built-in problem (Fig. 10b) */
    if (!k->builtin && !c->path)
        return eeh_fail(err, EEH_E_INPUT, "study '%s' needs a problem file (the built-in problem is the optimisation "
                                          "of Fig. 10b; open the case with a file that has the study's sections)", command);
    study_problem pb;
    eeh_status s = eeh_study_problem_load(&pb, k, c->path, (const char *const *)c->sets, c->n_sets, 0, err);
    char tmp[EEH_IO_PATH_MAX] = "";
    if (s == EEH_OK && !out_dir) {
        const char *t = getenv("TMPDIR");
        if (!t || !t[0]) t = "/tmp";
        if ((size_t)snprintf(tmp, sizeof tmp, "%s/eeh-study-XXXXXX", t) >= sizeof tmp || !mkdtemp(tmp)) {
            s = eeh_fail(err, EEH_E_IO, "cannot create a temporary directory in %s: %s", t, strerror(errno));
            tmp[0] = '\0';
        }
        out_dir = tmp;
    }
    if (s == EEH_OK) {
        eeh_study_options o = {0};
        o.out_dir = out_dir;
        o.resume = resume;
        o.quiet = 1;
        o.stop = &c->stop;
        o.sets = (const char *const *)c->sets; /* the report's problem.set: `eeh check` re-applies them */
        o.n_sets = c->n_sets;
        o.watch = c->watch;
        o.watch_user = c->watch_user;
        study_outcome oc;
        s = eeh_study_run(&pb, &o, NULL, &oc, err);
        /* a kind that writes no report without a design evaluated (a stop
         * before the first): out_dir may hold an earlier run's, which is not
         * this run's result */
        if (s == EEH_OK && !oc.wrote)
            s = oc.interrupted ? eeh_fail(err, EEH_E_INTERRUPTED,
                                          "%s interrupted before any design was evaluated: no report", command)
                               : eeh_fail(err, EEH_E_SOLVER, "%s: no design evaluated: no report", command);
    }
    eeh_study_problem_free(&pb);
    char path[EEH_IO_PATH_MAX];
    if (s == EEH_OK && (s = join(path, sizeof path, out_dir, k->report, err)) == EEH_OK) s = read_text(path, json, err);
    c->stop = 0; /* cleared when the study returns (an interrupt just before it began still counts) */
    if (tmp[0]) nftw(tmp, rm_entry, 16, FTW_DEPTH | FTW_PHYS);
    return s;
}

char *eeh_keys_json(void)
{
    char *out = NULL;
    eeh_error err;
    return dump(eeh_keys_doc(), &out, &err) == EEH_OK ? out : NULL;
}

char *eeh_figures_json(void)
{
    char *out = NULL;
    eeh_error err;
    return dump(eeh_figures_doc(), &out, &err) == EEH_OK ? out : NULL;
}

char *eeh_find_problem(const char *name)
{
    char path[EEH_PATH_LEN];
    return name && eeh_problem_find(name, path, sizeof path) ? strdup(path) : NULL;
}

char *eeh_problems_json(void)
{
    char *out = NULL;
    eeh_error err;
    return dump(eeh_problems_doc(), &out, &err) == EEH_OK ? out : NULL;
}

/* ---- results as values ---- */

struct eeh_result {
    eeh_summary s;
    eeh_trace tr;
    json_t *doc; /* the summary document (its "estimate", "warnings") */
};

eeh_status eeh_case_run(eeh_case *c, eeh_result **out, eeh_error *err)
{
    *out = NULL;
    eeh_result *r = calloc(1, sizeof *r);
    if (!r) return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    eeh_status st = case_enter(c, err);
    if (st == EEH_OK) {
        st = case_run(c, &r->tr, &r->s, err);
        if (st == EEH_OK && !(r->doc = case_summary_json(c, &r->s)))
            st = eeh_fail(err, EEH_E_NOMEM, "out of memory building the summary");
        case_leave(c);
    }
    if (st) {
        eeh_result_destroy(r);
        return st;
    }
    *out = r;
    return EEH_OK;
}

void eeh_result_destroy(eeh_result *r)
{
    if (!r) return;
    eeh_trace_destroy(&r->tr);
    json_decref(r->doc);
    free(r);
}

eeh_status eeh_result_number(const eeh_result *r, const char *figure, double *value, eeh_error *err)
{
    *value = NAN;
    if (!figure) return eeh_fail(err, EEH_E_INPUT, "no figure name (eeh_figures_json lists them)");
    eeh_status st = eeh_summary_get(&r->s, figure, value, err);
    if (st) eeh_fail(err, st, "unknown summary figure '%s' (eeh_figures_json lists them)", figure);
    return st;
}

const char *eeh_result_unit(const eeh_result *r, const char *figure)
{
    (void)r;
    size_t n;
    const eeh_summary_info *t = eeh_summary_table(&n);
    for (size_t i = 0; figure && i < n; i++)
        if (!strcmp(t[i].name, figure)) return t[i].unit;
    return NULL;
}

int eeh_result_valid(const eeh_result *r) { return eeh_summary_valid(&r->s); }

size_t eeh_result_n_warnings(const eeh_result *r) { return json_array_size(json_object_get(r->doc, "warnings")); }

const char *eeh_result_warning(const eeh_result *r, size_t i)
{
    return json_string_value(json_array_get(json_object_get(r->doc, "warnings"), i));
}

const char *eeh_result_estimate(const eeh_result *r) { return json_string_value(json_object_get(r->doc, "estimate")); }

void eeh_result_window(const eeh_result *r, double *t0, double *t1)
{
    *t0 = r->s.window_start;
    *t1 = r->s.window_end;
}

size_t eeh_result_n_channels(const eeh_result *r) { return r->tr.n_channels; }
size_t eeh_result_n_samples(const eeh_result *r) { return r->tr.n_samples; }

const char *eeh_result_channel_name(const eeh_result *r, size_t c)
{
    return c < r->tr.n_channels ? r->tr.names[c] : NULL;
}

const char *eeh_result_channel_unit(const eeh_result *r, size_t c)
{
    return c < r->tr.n_channels ? r->tr.units[c] : NULL;
}

int eeh_result_channel_index(const eeh_result *r, const char *name)
{
    return name ? eeh_trace_channel(&r->tr, name) : -1;
}

size_t eeh_result_channel_copy(const eeh_result *r, size_t c, double *buf, size_t n)
{
    if (c >= r->tr.n_channels || !buf) return 0;
    size_t k = n < r->tr.n_samples ? n : r->tr.n_samples;
    for (size_t i = 0; i < k; i++) buf[i] = eeh_trace_at(&r->tr, i, (int)c);
    return k;
}

eeh_status eeh_result_json(const eeh_result *r, char **json, eeh_error *err)
{
    return dump(json_incref(r->doc), json, err);
}

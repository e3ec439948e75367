/* study.c: the table of study kinds and what reaches a kind through it
 * (study/study.h): the one place that names optimize | scan | pareto |
 * calibrate. Adding a kind: its file (study/core/kind.h's ops) and one row here. */
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "study/core/internal.h"
#include "study/study.h"

/* the rows, each defined in its kind's file (kinds/X.c) */
extern const eeh_study_kind study_kind_optimize, study_kind_scan, study_kind_pareto, study_kind_calibrate;
static const eeh_study_kind *const kinds[] = {&study_kind_optimize, &study_kind_scan, &study_kind_pareto,
                                              &study_kind_calibrate};
#define N_KINDS (sizeof kinds / sizeof kinds[0])

const eeh_study_kind *eeh_study_kind_at(size_t i) { return i < N_KINDS ? kinds[i] : NULL; }

const eeh_study_kind *eeh_study_kind_find(const char *name)
{
    for (size_t i = 0; name && i < N_KINDS; i++)
        if (!strcmp(name, kinds[i]->name)) return kinds[i];
    return NULL;
}

void eeh_study_kind_list(char *buf, size_t n)
{
    size_t len = 0;
    if (n) buf[0] = '\0';
    for (size_t i = 0; i < N_KINDS && len < n; i++)
        len += (size_t)snprintf(buf + len, n - len, "%s%s", i ? ", " : "", kinds[i]->name);
}

eeh_status eeh_study_problem_load(study_problem *pb, const eeh_study_kind *k, const char *path,
                                  const char *const *sets, size_t n_sets, int jobs, eeh_error *err)
{
    memset(pb, 0, sizeof *pb);
    if (!path && !k->builtin)
        return eeh_fail(err, EEH_E_INPUT, "study '%s' needs a problem file (with its %s sections)", k->name,
                        k->sections);
    eeh_status s = k->parse(pb, path, sets, n_sets, jobs, err);
    if (s) {
        memset(pb, 0, sizeof *pb);
        return s;
    }
    pb->kind = k;
    return EEH_OK;
}

void eeh_study_problem_free(study_problem *pb)
{
    if (pb->kind && pb->own) pb->kind->release(pb);
    memset(pb, 0, sizeof *pb);
}

study_kind_jobs eeh_study_problem_jobs(const study_problem *pb)
{
    study_kind_jobs kj = {pb->kind ? pb->kind->jobs : NULL, pb->own};
    if (!kj.ops) kj.own = NULL;
    return kj;
}

eeh_status eeh_study_run(const study_problem *pb, const eeh_study_options *o, FILE *out, study_outcome *oc,
                         eeh_error *err)
{
    memset(oc, 0, sizeof *oc);
    return pb->kind->run(pb, o, out, oc, err);
}

/* `eeh check`: the report's kind ("command") checks it; a report of no kind
 * with a check goes to the first kind's (optimize), which says which
 * reports it checks. */
eeh_status eeh_study_check(const char *report_json, FILE *out, int *pass, eeh_error *err)
{
    *pass = 0;
    char *data = NULL;
    size_t len = 0;
    eeh_status s = study_read_file(report_json, &data, &len, err);
    if (s) return eeh_fail(err, EEH_E_INPUT, "%s: cannot read report: %s", report_json, strerror(errno));
    json_t *root = json_loadb(data, len, 0, NULL);
    const eeh_study_kind *k = eeh_study_kind_find(root ? json_string_value(json_object_get(root, "command")) : NULL);
    if (!k || !k->check) k = kinds[0];
    s = k->check(report_json, data, len, root, out, pass, err);
    json_decref(root);
    free(data);
    return s;
}

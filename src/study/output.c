/* output.c: the result lines of a study command (study/kind.h), shared
 * by the kinds whose result is an eeh_study_result. */
#include <stdio.h>
#include <string.h>

#include "eeh/params.h"
#include "study/internal.h"
#include "study/kind.h"

static const char *unit_of(const char *key)
{
    const char *u = eeh_param_unit(key);
    return strcmp(u, "1") ? u : "";
}

void study_say_best(const eeh_study *st, const eeh_study_point *best, const char *word, FILE *out)
{
    fprintf(out, "%s%s:", word, best->feasible ? "" : " (violates a constraint)");
    for (size_t i = 0; i < st->n_var; i++)
        fprintf(out, "%s %s = %.8g%s%s", i ? "," : "", st->var[i].key, best->x[i], unit_of(st->var[i].key)[0] ? " " : "",
                unit_of(st->var[i].key));
    fprintf(out, "; %s = %.8g (%s)\n", st->objective, best->f, st->maximize ? "maximised" : "minimised");
    for (size_t k = 0; k < st->n_con; k++) fprintf(out, "  %s = %.6g\n", st->con[k].figure, best->g[k]);
    for (size_t i = 0; i < st->n_var; i++) {
        int side = eeh_study_at_bound(st, i, best->x[i]);
        char t[256];
        if (!side) continue;
        eeh_study_bound_text(st, i, best->x[i], side, t, sizeof t);
        fprintf(out, "  %s\n", t);
    }
}

void study_say_counts(const char *name, const eeh_study_options *o, const eeh_study_result *r, int wrote, FILE *out)
{
    const char *dir = o->out_dir ? o->out_dir : "";
    if (!o->quiet)
        fprintf(out,
                "%ld evaluations simulated (%ld from the journal, %ld cache hits, %ld failed), %.2f s on %d %s; %s%s%s\n",
                r->counts.simulated, r->counts.resumed, r->counts.cache_hits, r->counts.failed, r->wall_time,
                r->counts.workers,
                !strcmp(r->counts.backend, "mpi") ? (r->counts.workers == 1 ? "MPI rank" : "MPI ranks")
                : r->counts.workers == 1          ? "thread"
                                                  : "threads",
                wrote ? "report in " : "no report written", wrote ? dir : "", wrote ? "/" : "");
    else if (!r->found)
        fprintf(stderr, "eeh %s: no successful evaluation; %s%s%s\n", name, wrote ? "report in " : "no report written",
                wrote ? dir : "", wrote ? "/" : "");
}

/* study_args.c: the options every study command shares (optimize, scan,
 * pareto, calibrate, ...), parsed in one place:
 *
 *   [PROBLEM] --out DIR|--out=DIR  --resume  --quiet|-q  --set KEY=VALUE...
 *   -j N|--jobs N|--jobs=N|-jN  --progress  --format png|svg|pdf
 *
 * --set is applied to the study's base parameters after the file (like
 * `eeh simulate --set`), -j overrides [study] threads (results do not
 * depend on it). A command with options of its own passes an `extra`
 * callback that is offered every argument first. */
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"

/* Most worker threads -j accepts (the range of [study] threads). */
#define MAX_JOBS 64

static int parse_jobs(const char *cmd, const char *v, int *jobs)
{
    char *end = NULL;
    long n = v[0] >= '0' && v[0] <= '9' ? strtol(v, &end, 10) : -1;
    if (!end || *end != '\0' || n < 1 || n > MAX_JOBS) {
        eeh_cli_usage_error(cmd, "-j %s: allowed an integer in [1, %d] (worker threads)", v, MAX_JOBS);
        return -1;
    }
    *jobs = (int)n;
    return 1;
}

int eeh_cli_study_args(eeh_cli_study *s, const char *cmd, int need_problem, int argc, char **argv,
                       eeh_cli_extra_fn extra, void *user)
{
    memset(s, 0, sizeof *s);
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = NULL;
        int r = extra ? extra(user, argc, argv, &i) : 0;
        if (r == 0) r = eeh_cli_problem_arg(&s->po, cmd, argc, argv, &i);
        if (r == 0 && (r = eeh_cli_value(argc, argv, &i, "--out", &s->out)) > 0 && !s->out[0])
            r = -eeh_cli_usage_error(cmd, "--out: empty directory name");
        if (r == 0 && (eeh_cli_flag(a, "--resume"))) r = s->o.resume = 1;
        if (r == 0 && (eeh_cli_flag(a, "--quiet") || eeh_cli_flag(a, "-q"))) r = s->o.quiet = 1;
        if (r == 0 && eeh_cli_flag(a, "--progress")) r = s->o.progress = 1;
        if (r == 0 && ((r = eeh_cli_value(argc, argv, &i, "--jobs", &v)) != 0 ||
                       (r = eeh_cli_value(argc, argv, &i, "-j", &v)) != 0))
            r = r < 0 ? -1 : parse_jobs(cmd, v, &s->o.jobs);
        if (r == 0 && strncmp(a, "-j", 2) == 0 && a[2] >= '0' && a[2] <= '9') r = parse_jobs(cmd, a + 2, &s->o.jobs);
        if (r == 0 && (r = eeh_cli_value(argc, argv, &i, "--format", &s->o.plot_format)) > 0) {
            const char *f = s->o.plot_format;
            if (strcmp(f, "png") && strcmp(f, "svg") && strcmp(f, "pdf"))
                r = -eeh_cli_usage_error(cmd, "--format %s: allowed png, svg or pdf", f);
        }
        if (r == 0 && (r = eeh_cli_value(argc, argv, &i, "--style", &v)) > 0) r = eeh_cli_style(cmd, v, &s->o.plot_paper);
        if (r == 0) r = -eeh_cli_usage_error(cmd, "unknown option '%s'", a);
        if (r < 0) {
            eeh_cli_study_free(s);
            return -1;
        }
    }
    if (need_problem && !s->po.file) {
        eeh_cli_study_free(s);
        eeh_cli_usage_error(cmd, "a problem file is needed (eeh %s PROBLEM)", cmd);
        return -1;
    }
    s->o.sets = s->po.sets;
    s->o.n_sets = s->po.n_sets;
    return 0;
}

eeh_status eeh_cli_study_load(const eeh_cli_study *s, eeh_study *st, eeh_error *err)
{
    eeh_status r = eeh_study_load(st, s->po.file, err);
    for (size_t k = 0; r == EEH_OK && k < s->po.n_sets; k++) r = eeh_study_set(st, s->po.sets[k], err);
    if (r == EEH_OK && s->po.n_sets) r = eeh_study_check_base(st, err);
    if (r == EEH_OK && s->o.jobs > 0) st->threads = s->o.jobs;
    return r;
}

void eeh_cli_study_free(eeh_cli_study *s)
{
    eeh_cli_problem_free(&s->po);
    s->o.sets = NULL;
    s->o.n_sets = 0;
}

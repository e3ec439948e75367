/* study_args.c: the options every study command shares (optimize, scan,
 * pareto, calibrate, ...), parsed in one place:
 *
 *   [PROBLEM] --out DIR|--out=DIR  --resume  --quiet|-q  --set KEY=VALUE...
 *   -j N|--jobs N|--jobs=N|-jN  --progress  --format png|svg|pdf  --style S
 *
 * on the one option parser (eeh_cli_parse: prefixes, bundling, "--").
 * --set is applied to the study's base parameters after the file (like
 * `eeh simulate --set`), -j overrides [study] threads (results do not
 * depend on it). */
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

enum { O_OUT, O_RESUME, O_QUIET, O_SET, O_JOBS, O_PROGRESS, O_FORMAT, O_STYLE, O_N };
static const eeh_cli_opt study_opts[O_N] = {
    [O_OUT] = {"out", 0, 1},          [O_RESUME] = {"resume", 0, 0},     [O_QUIET] = {"quiet", 'q', 0},
    [O_SET] = {"set", 0, 1},          [O_JOBS] = {"jobs", 'j', 1},       [O_PROGRESS] = {"progress", 0, 0},
    [O_FORMAT] = {"format", 0, 1},    [O_STYLE] = {"style", 0, 1},
};

typedef struct {
    eeh_cli_study *s;
    const char *cmd;
} study_ctx;

static int study_opt(void *user, int k, const char *v)
{
    study_ctx *c = user;
    eeh_cli_study *s = c->s;
    switch (k) {
    case O_OUT:
        if (!v[0]) return -eeh_cli_usage_error(c->cmd, "--out: empty directory name");
        s->out = v;
        return 0;
    case O_RESUME: s->o.resume = 1; return 0;
    case O_QUIET: s->o.quiet = 1; return 0;
    case O_SET: return eeh_cli_problem_set(&s->po, v);
    case O_JOBS: return parse_jobs(c->cmd, v, &s->o.jobs) < 0 ? -1 : 0;
    case O_PROGRESS: s->o.progress = 1; return 0;
    case O_FORMAT:
        if (strcmp(v, "png") && strcmp(v, "svg") && strcmp(v, "pdf"))
            return -eeh_cli_usage_error(c->cmd, "--format %s: allowed png, svg or pdf", v);
        s->o.plot_format = v;
        return 0;
    default: return eeh_cli_style(c->cmd, v, &s->o.plot_paper) < 0 ? -1 : 0;
    }
}

static int study_operand(void *user, const char *arg)
{
    study_ctx *c = user;
    return eeh_cli_problem_file(&c->s->po, c->cmd, arg);
}

int eeh_cli_study_args(eeh_cli_study *s, const char *cmd, int need_problem, int argc, char **argv)
{
    memset(s, 0, sizeof *s);
    study_ctx c = {s, cmd};
    int r = eeh_cli_parse(argc, argv, study_opts, O_N, study_opt, study_operand, &c);
    if (r) {
        eeh_cli_study_free(s);
        return r;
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

void eeh_cli_study_free(eeh_cli_study *s)
{
    eeh_cli_problem_free(&s->po);
    s->o.sets = NULL;
    s->o.n_sets = 0;
}

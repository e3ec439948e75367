/* commands.c: the ONE table of `eeh` subcommands. To add a command, write
 * cmd_NAME.c (a run function and a usage text), declare both in cli.h and
 * add a line here. */
#include <string.h>

#include "cli/cli.h"
#include "cli/cmd_study.h"

/* The options every study command shares (parsed by eeh_cli_study_args).
 * Every help text: a "usage:" line (continued under the command's first
 * argument), lines of at most 80 columns (tests/cli/test_cli.c). */
#define STUDY_OPTIONS                                                                       \
    "  --out DIR, --out=DIR  output directory (default: the working folder\n"              \
    "                        out/<problem name>/)\n"                                        \
    "  --resume              continue from DIR's journal without redoing evaluations\n"    \
    "  --quiet, -q           nothing on stdout on success, no progress\n"                  \
    "  --set KEY=VALUE       override a model parameter of the problem (repeatable,\n"     \
    "                        applied in order after the file; not a design variable;\n"    \
    "                        see `eeh keys`)\n"                                             \
    "  -j N, --jobs N        worker threads (default [study] threads); the results do\n"   \
    "                        not depend on it\n"                                            \
    "  --progress            progress as log lines on stderr every 5 s (also when it\n"   \
    "                        is not a terminal)\n"                                          \
    "  --format png|svg|pdf  format of the plots (default png)\n"                          \
    "  --style paper|screen  plots for a paper: one journal column (3.5 in), 8 pt,\n"      \
    "                        greyscale-safe lines (best with --format pdf or svg);\n"      \
    "                        default screen\n\n"                                            \
    "A long option may be abbreviated to a unique prefix, short options may be\n"      \
    "bundled (-qj4), and `--` ends the options.\n"
/* the options after "usage: eeh NAME PROBLEM ", continued on a second line */
#define STUDY_SYNOPSIS1 "[--out DIR] [--resume] [--quiet] [--set K=V]...\n"
#define STUDY_SYNOPSIS2 "[-j N] [--progress] [--format F] [--style S]\n\n"

static const char usage_optimize[] =
    "usage: eeh optimize [PROBLEM] " STUDY_SYNOPSIS1 "                    " STUDY_SYNOPSIS2
    "Global search then local polish of the problem's design variables; without\n"
    "PROBLEM the built-in paper problem (Fig. 10b). Writes DIR/report.json (status,\n"
    "optimum with every summary figure, variables on a bound), report.md,\n"
    "history.csv and plots (convergence, slices).\n\n" STUDY_OPTIONS;
static const char usage_scan[] =
    "usage: eeh scan PROBLEM " STUDY_SYNOPSIS1 "                " STUDY_SYNOPSIS2
    "Grid or Latin-hypercube parameter study over the variables ([scan]; without it\n"
    "the default grid, announced with its design count and estimated time first).\n"
    "Writes DIR/scan.json, scan.csv, scan.md and plots.\n\n" STUDY_OPTIONS;
static const char usage_pareto[] =
    "usage: eeh pareto PROBLEM " STUDY_SYNOPSIS1 "                  " STUDY_SYNOPSIS2
    "Epsilon-constraint front between two objectives ([pareto]). Writes\n"
    "DIR/pareto.json, pareto.csv, pareto.md and the plot.\n\n" STUDY_OPTIONS;
static const char usage_calibrate[] =
    "usage: eeh calibrate PROBLEM " STUDY_SYNOPSIS1 "                     " STUDY_SYNOPSIS2
    "Least-squares fit of the problem's variables to its [target NAME] sections\n"
    "(NLopt global search then local polish); writes calibration.json,\n"
    "calibration.md (targets, residuals, sensitivity) and fit.png. A design whose\n"
    "runs lose wheel-rail contact or break a [constraint FIGURE] is infeasible.\n"
    "--set is refused for a variable and for a key a target searches; the report\n"
    "records the --set list.\n\n" STUDY_OPTIONS;
static const char usage_check[] =
    "usage: eeh check REPORT... [--quiet]\n\n"
    "Re-run the problem of each committed report (writing nothing) and compare the\n"
    "optimum with the report within the problem's [check] tolerances; exit 0 only if\n"
    "all hold.\n\n"
    "  --quiet, -q  no table; a report that does not hold is still named on stderr\n";

const eeh_cli_command eeh_cli_commands[] = {
    {"simulate", eeh_cmd_simulate, "run one simulation; write the trace, the summary and plots", eeh_usage_simulate},
    {"keys", eeh_cmd_keys, "list every parameter key: unit, default, allowed range, meaning", eeh_usage_keys},
    {"figures", eeh_cmd_figures, "list every summary figure with unit and meaning ([objective] names)",
     eeh_usage_figures},
    {"problems", eeh_cmd_problems, "list the problems found by name (./problems, the installed ones)",
     eeh_usage_problems},
    {"modes", eeh_cmd_modes, "vehicle, track and lever natural frequencies; excitation frequencies",
     eeh_usage_modes},
    {"irregularity", eeh_cmd_irregularity, "generate and inspect the track irregularity of a problem",
     eeh_usage_irregularity},
    {"optimize", eeh_cmd_study, "maximise/minimise a figure over design variables (NLopt)", usage_optimize},
    {"scan", eeh_cmd_study, "grid or Latin-hypercube parameter study", usage_scan},
    {"pareto", eeh_cmd_study, "Pareto front between two objectives (epsilon-constraint)", usage_pareto},
    {"calibrate", eeh_cmd_study, "fit parameters to published or measured targets (least squares)", usage_calibrate},
    {"check", eeh_cmd_check, "re-run committed reports and compare with their tolerances", usage_check},
    {NULL, NULL, NULL, NULL},
};

const eeh_cli_command *eeh_cli_find(const char *name)
{
    for (const eeh_cli_command *c = eeh_cli_commands; c->name; c++)
        if (strcmp(c->name, name) == 0) return c;
    return NULL;
}

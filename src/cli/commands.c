/* commands.c: the ONE table of `eeh` subcommands. To add a command, write
 * cmd_NAME.c (a run function and a usage text), declare both in cli.h and
 * add a line here. */
#include <string.h>

#include "cli/cli.h"
#include "cli/cmd_study.h"

static const char usage_optimize[] =
    "eeh optimize [PROBLEM] [--out DIR] [--resume] [--quiet]\n"
    "  Global search then local polish of the problem's design variables; without PROBLEM the built-in\n"
    "  paper problem (Fig. 10b). Writes out/<problem>/report.json, report.md, history.csv, plots.\n";
static const char usage_scan[] =
    "eeh scan PROBLEM [--out DIR] [--resume] [--quiet]\n  Grid or Latin-hypercube parameter study over the variables (table and plot).\n";
static const char usage_pareto[] =
    "eeh pareto PROBLEM [--out DIR] [--resume] [--quiet]\n  Epsilon-constraint front between two objectives (non-dominated set and plot).\n";
static const char usage_check[] =
    "eeh check REPORT...\n  Re-run the problem of each committed report and compare the optimum with the problem's\n"
    "  [check] tolerances; exit 0 only if all hold.\n";

const eeh_cli_command eeh_cli_commands[] = {
    {"simulate", eeh_cmd_simulate, "run one simulation; write the trace, the summary and plots", eeh_usage_simulate},
    {"keys", eeh_cmd_keys, "list every parameter key: unit, default, allowed range, meaning", eeh_usage_keys},
    {"modes", eeh_cmd_modes, "natural frequencies and mode shapes of the track and the lever", eeh_usage_modes},
    {"irregularity", eeh_cmd_irregularity, "generate and inspect the track irregularity of a problem",
     eeh_usage_irregularity},
    {"optimize", eeh_cmd_optimize, "maximise/minimise a figure over design variables (NLopt)", usage_optimize},
    {"scan", eeh_cmd_scan, "grid or Latin-hypercube parameter study", usage_scan},
    {"pareto", eeh_cmd_pareto, "Pareto front between two objectives (epsilon-constraint)", usage_pareto},
    {"check", eeh_cmd_check, "re-run committed reports and compare with their tolerances", usage_check},
    {NULL, NULL, NULL, NULL},
};

const eeh_cli_command *eeh_cli_find(const char *name)
{
    for (const eeh_cli_command *c = eeh_cli_commands; c->name; c++)
        if (strcmp(c->name, name) == 0) return c;
    return NULL;
}

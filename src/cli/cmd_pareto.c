/* cmd_pareto.c: `eeh pareto PROBLEM` (epsilon-constraint front). */
#include "cli/cmd_study.h"

int eeh_cmd_pareto(int argc, char **argv) { return eeh_cmd_study_run("pareto", argc, argv); }

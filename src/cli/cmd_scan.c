/* cmd_scan.c: `eeh scan PROBLEM` (grid or Latin hypercube over the variables). */
#include "cli/cmd_study.h"

int eeh_cmd_scan(int argc, char **argv) { return eeh_cmd_study_run("scan", argc, argv); }

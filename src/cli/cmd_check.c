/* cmd_check.c: `eeh check REPORT...`: re-run the problem each report came
 * from and compare with the problem's [check] tolerances. Exit 0 only if
 * every figure of every report holds. */
#include <stdio.h>
#include <string.h>

#include "cli/cli.h"
#include "cli/cmd_study.h"
#include "eeh/study.h"

int eeh_cmd_check(int argc, char **argv)
{
    int quiet = 0, n = 0;
    for (int i = 1; i < argc; i++)
        if (!strcmp(argv[i], "--quiet") || !strcmp(argv[i], "-q")) quiet = 1;
        else if (argv[i][0] == '-' && argv[i][1] != '\0' && strcmp(argv[i], "--") != 0)
            return eeh_cli_usage_error("check", "unknown option '%s'", argv[i]);
        else if (strcmp(argv[i], "--") != 0) n++;
    if (n == 0) return eeh_cli_usage_error("check", "a report is needed (eeh check REPORT.json... [--quiet])");
    int rc = 0; /* 2 if any report is bad input, else 1 if any check failed or could not run */
    for (int i = 1; i < argc; i++) {
        int pass = 0;
        eeh_error err = {0};
        if (!strcmp(argv[i], "--quiet") || !strcmp(argv[i], "-q") || !strcmp(argv[i], "--")) continue;
        if (eeh_study_check(argv[i], quiet ? NULL : stdout, &pass, &err)) {
            int r = eeh_cli_error(&err);
            if (r > rc) rc = r;
        } else if (!pass) {
            if (quiet) fprintf(stderr, "eeh: check %s: FAIL (run without --quiet for the table)\n", argv[i]);
            if (rc < 1) rc = 1;
        }
    }
    return rc;
}

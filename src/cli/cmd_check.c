/* cmd_check.c: `eeh check REPORT...`: re-run the problem each report came
 * from and compare with the problem's [check] tolerances. Exit 0 only if
 * every figure of every report holds. */
#include <stdio.h>

#include "cli/cli.h"
#include "cli/cmd_study.h"
#include "eeh/study.h"

int eeh_cmd_check(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: eeh check REPORT.json...\n");
        return 2;
    }
    int rc = 0; /* 2 if any report is bad input, else 1 if any check failed or could not run */
    for (int i = 1; i < argc; i++) {
        int pass = 0;
        eeh_error err = {0};
        if (eeh_study_check(argv[i], stdout, &pass, &err)) {
            int r = eeh_cli_error(&err);
            if (r > rc) rc = r;
        } else if (!pass && rc < 1) {
            rc = 1;
        }
    }
    return rc;
}

/* cmd_check.c: `eeh check REPORT...`: re-run the problem each report came
 * from and compare with the problem's [check] tolerances. Exit 0 only if
 * every figure of every report holds. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "cli/cmd_study.h"
#include "eeh/study.h"

typedef struct {
    int quiet, n;
    char **reports; /* the operands, in order */
} check_opts;
static int check_opt(void *user, int k, const char *v)
{
    (void)k, (void)v;
    ((check_opts *)user)->quiet = 1;
    return 0;
}
static int check_operand(void *user, const char *arg)
{
    check_opts *c = user;
    c->reports[c->n++] = (char *)arg;
    return 0;
}

int eeh_cmd_check(int argc, char **argv)
{
    static const eeh_cli_opt opts[] = {{"quiet", 'q', 0}};
    check_opts c = {0, 0, calloc((size_t)argc, sizeof(char *))};
    if (!c.reports) {
        eeh_cli_print_error("out of memory");
        return EEH_EXIT_RUNTIME;
    }
    int r = eeh_cli_parse(argc, argv, opts, 1, check_opt, check_operand, &c);
    if (r || c.n == 0) {
        free(c.reports);
        if (r) return r > 0 ? EEH_EXIT_OK : EEH_EXIT_INPUT;
        return eeh_cli_usage_error("check", "a report is needed (eeh check REPORT.json... [--quiet])");
    }
    int rc = 0; /* 2 if any report is bad input, else 1 if any check failed or could not run */
    for (int i = 0; i < c.n; i++) {
        int pass = 0;
        eeh_error err = {0};
        if (eeh_study_check(c.reports[i], c.quiet ? NULL : stdout, &pass, &err)) {
            int e = eeh_cli_error(&err);
            if (e > rc) rc = e;
        } else if (!pass) {
            if (c.quiet) fprintf(stderr, "eeh: check %s: FAIL (run without --quiet for the table)\n", c.reports[i]);
            if (rc < 1) rc = 1;
        }
    }
    free(c.reports);
    return rc;
}

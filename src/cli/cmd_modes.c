/* cmd_modes.c: `eeh modes` — natural frequencies of the track and lever.
 *
 * TODO(lead): the library function is not decided yet (something like
 * eeh_modes(const eeh_params *, eeh_modes_report *, eeh_error *)). The
 * arguments are parsed and the problem is loaded and checked, so bad input
 * is reported now; the computation is dispatched at the marked line once
 * the function exists. */
#include <string.h>

#include "cli/cli.h"

const char eeh_usage_modes[] =
    "usage: eeh modes [PROBLEM] [--set SECTION.KEY=VALUE]... [--json FILE|-]\n\n"
    "Natural frequencies of the track (rail on its supports) and of the lever\n"
    "of the problem. (Not available yet in this build.)\n\n"
    "  PROBLEM      problem file (default: the built-in default problem)\n"
    "  --set K=V    override a parameter (repeatable, applied in order)\n"
    "  --json F     write the result as JSON to F ('-' = stdout)\n";

int eeh_cmd_modes(int argc, char **argv)
{
    eeh_cli_problem po = {0};
    const char *json = NULL;
    for (int i = 1; i < argc; i++) {
        int r = eeh_cli_problem_arg(&po, "modes", argc, argv, &i);
        if (r == 0) r = eeh_cli_value(argc, argv, &i, "--json", &json);
        if (r == 0) r = -eeh_cli_usage_error("modes", "unknown option '%s'", argv[i]);
        if (r < 0) {
            eeh_cli_problem_free(&po);
            return EEH_EXIT_INPUT;
        }
    }
    eeh_problem pb;
    eeh_error err = {0};
    eeh_status st = eeh_cli_problem_load(&po, &pb, &err);
    eeh_cli_problem_free(&po);
    if (st) {
        eeh_problem_free(&pb);
        return eeh_cli_error(&err);
    }
    /* TODO(lead): call the modal analysis here and print/write its report. */
    (void)json;
    eeh_problem_free(&pb);
    fprintf(stderr, "eeh: modes: not available yet\n");
    return EEH_EXIT_RUNTIME;
}

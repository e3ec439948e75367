/* cmd_irregularity.c: `eeh irregularity` — the track irregularity of a
 * problem as a profile and its PSD.
 *
 * TODO(lead): dispatch to the irregularity report once its library side
 * is settled (eeh_irreg_create / eeh_irreg_at / eeh_irreg_psd exist in
 * eeh/irregularity.h; the CSV/plot layout of the report is still open).
 * Arguments are parsed and the problem is checked already. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"

const char eeh_usage_irregularity[] =
    "usage: eeh irregularity [PROBLEM] [--set SECTION.KEY=VALUE]... [--length M] [--out DIR]\n\n"
    "Generates the track irregularity the problem describes over a length of\n"
    "track and writes the profile and its PSD against the target PSD.\n"
    "(Not available yet in this build.)\n\n"
    "  PROBLEM      problem file (default: the built-in default problem)\n"
    "  --set K=V    override a parameter (repeatable, applied in order)\n"
    "  --length M   track length in m (default: 200)\n"
    "  --out DIR    output directory (default: results/<problem>/irregularity)\n";

int eeh_cmd_irregularity(int argc, char **argv)
{
    eeh_cli_problem po = {0};
    const char *length = NULL, *out = NULL;
    for (int i = 1; i < argc; i++) {
        int r = eeh_cli_problem_arg(&po, "irregularity", argc, argv, &i);
        if (r == 0) r = eeh_cli_value(argc, argv, &i, "--length", &length);
        if (r == 0) r = eeh_cli_value(argc, argv, &i, "--out", &out);
        if (r == 0) r = -eeh_cli_usage_error("irregularity", "unknown option '%s'", argv[i]);
        if (r < 0) {
            eeh_cli_problem_free(&po);
            return EEH_EXIT_INPUT;
        }
    }
    if (length) {
        char *end;
        double L = strtod(length, &end);
        if (end == length || *end != '\0' || !isfinite(L) || !(L > 0) || L > 1e5) {
            eeh_cli_problem_free(&po);
            return eeh_cli_usage_error("irregularity", "--length %s: allowed (0, 1e5] m", length);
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
    /* TODO(lead): generate the profile and write DIR/irregularity.csv, psd.csv, plots. */
    (void)out;
    eeh_problem_free(&pb);
    fprintf(stderr, "eeh: irregularity: not available yet\n");
    return EEH_EXIT_RUNTIME;
}

/* cmd_figures.c: `eeh figures` — every summary figure (what [objective],
 * [constraint FIGURE] and [pareto] objective2 accept), straight from the
 * summary table (observe/summary.c). */
#include <jansson.h>
#include <string.h>

#include "cli/cli.h"
#include "eeh/report.h"
#include "report/json.h"
#include "eeh/sim.h"

const char eeh_usage_figures[] =
    "usage: eeh figures [--json]\n\n"
    "Lists every summary figure of a run: its name (as [objective] maximize =\n"
    "NAME, [constraint NAME] and [pareto] objective2 = NAME take it), its SI\n"
    "unit and its meaning. `eeh simulate` prints their values; a figure that\n"
    "does not apply to a run is null.\n\n"
    "  --json   print the table as a JSON array of {name, unit, doc} instead\n";

int eeh_cmd_figures(int argc, char **argv)
{
    int json = 0;
    for (int i = 1; i < argc; i++) {
        if (eeh_cli_flag(argv[i], "--json")) json = 1;
        else return eeh_cli_usage_error("figures", "unexpected argument '%s'", argv[i]);
    }
    size_t n;
    const eeh_summary_info *t = eeh_summary_table(&n);
    eeh_error err = {0};
    eeh_status st = EEH_OK;
    if (json) {
        json_t *arr = eeh_figures_doc();
        st = arr ? eeh_json_write(stdout, arr, &err) : eeh_fail(&err, EEH_E_NOMEM, "out of memory");
        json_decref(arr);
    } else {
        size_t w = 0;
        for (size_t i = 0; i < n; i++) w = strlen(t[i].name) > w ? strlen(t[i].name) : w;
        printf("%-*s  %-7s  %s\n", (int)w, "figure", "unit", "meaning");
        int width = eeh_cli_width(stdout);
        for (size_t i = 0; i < n; i++) {
            printf("%-*s  %-7s  ", (int)w, t[i].name, t[i].unit);
            eeh_cli_wrap(stdout, t[i].doc, (int)w + 11, (int)w + 11, width);
        }
    }
    if (st == EEH_OK && fflush(stdout) != 0) st = eeh_fail(&err, EEH_E_IO, "cannot write to stdout");
    return st ? eeh_cli_error(&err) : EEH_EXIT_OK;
}

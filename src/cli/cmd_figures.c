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

static int set_flag(void *user, int k, const char *v)
{
    (void)v;
    ((int *)user)[k] = 1;
    return 0;
}

int eeh_cmd_figures(int argc, char **argv)
{
    static const eeh_cli_opt opts[] = {{"json", 0, 0}};
    int json = 0;
    int r = eeh_cli_parse(argc, argv, opts, 1, set_flag, NULL, &json);
    if (r) return r > 0 ? EEH_EXIT_OK : EEH_EXIT_INPUT;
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

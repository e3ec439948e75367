/* cmd_problems.c: `eeh problems` — the problems found by name (the
 * library's eeh_problem_list: ./problems, then the installed ones), one
 * line each. */
#include <jansson.h>
#include <stdio.h>
#include <string.h>

#include "cli/cli.h"
#include "eeh/problem.h"
#include "report/json.h"

const char eeh_usage_problems[] =
    "usage: eeh problems [--json] [--paths]\n\n"
    "Lists the problems every command finds by name (`eeh optimize fig10b_ei_peak`),\n"
    "one line each: NAME and the first sentence of the file's leading comment. A\n"
    "name is looked for as a path, then in ./problems, then in $EEH_PROBLEM_PATH\n"
    "(colon-separated directories) if set, else in the installed\n"
    "share/eeh/problems; a name found earlier shadows a later one.\n\n"
    "  --paths  print the file of each problem (in full) instead of its description\n"
    "  --json   print a JSON array of {name, path, about}\n";

typedef struct list_ctx {
    int paths, width;
} list_ctx;

static void one(void *user, const char *name, const char *path, const char *about)
{
    list_ctx *c = user;
    const char *text = c->paths ? path : about;
    int w = (int)strlen(name) < 24 ? 24 : (int)strlen(name);
    int room = c->width - w - 2;
    if (c->paths || room < 10 || (int)strlen(text) <= room) printf("%-*s  %s\n", w, name, text);
    else printf("%-*s  %.*s...\n", w, name, room - 3, text);
}

static int problems_opt(void *user, int k, const char *v)
{
    (void)v;
    ((int *)user)[k] = 1;
    return 0;
}

int eeh_cmd_problems(int argc, char **argv)
{
    static const eeh_cli_opt opts[] = {{"json", 0, 0}, {"paths", 0, 0}};
    int flags[2] = {0, 0}; /* --json, --paths */
    int r = eeh_cli_parse(argc, argv, opts, 2, problems_opt, NULL, flags);
    if (r) return r > 0 ? EEH_EXIT_OK : EEH_EXIT_INPUT;
    list_ctx c = {flags[1], eeh_cli_width(stdout)};
    int json = flags[0];
    eeh_error err = {0};
    eeh_status st;
    if (json) {
        json_t *arr = eeh_problems_doc();
        st = arr ? eeh_json_write(stdout, arr, &err) : eeh_fail(&err, EEH_E_NOMEM, "out of memory");
        json_decref(arr);
    } else {
        st = eeh_problem_list(one, &c, &err);
    }
    if (st == EEH_OK && fflush(stdout) != 0) st = eeh_fail(&err, EEH_E_IO, "cannot write to stdout");
    return st ? eeh_cli_error(&err) : EEH_EXIT_OK;
}

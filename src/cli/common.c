/* common.c: helpers shared by the subcommands (errors, options, problem). */
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"

int eeh_cli_error(const eeh_error *err)
{
    fprintf(stderr, "eeh: %s\n", err->msg[0] ? err->msg : eeh_status_name(err->status));
    return err->status == EEH_E_INPUT ? EEH_EXIT_INPUT : EEH_EXIT_RUNTIME;
}

int eeh_cli_usage_error(const char *cmd, const char *fmt, ...)
{
    char msg[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    fprintf(stderr, "eeh: %s: %s (see `eeh help %s`)\n", cmd, msg, cmd);
    return EEH_EXIT_INPUT;
}

int eeh_cli_flag(const char *arg, const char *name) { return strcmp(arg, name) == 0; }
int eeh_cli_is_help(const char *arg) { return strcmp(arg, "-h") == 0 || strcmp(arg, "--help") == 0; }

int eeh_cli_value(int argc, char **argv, int *i, const char *name, const char **value)
{
    const char *a = argv[*i];
    size_t n = strlen(name);
    if (strncmp(a, name, n) != 0) return 0;
    if (a[n] == '=') {
        *value = a + n + 1;
        return 1;
    }
    if (a[n] != '\0') return 0;
    if (*i + 1 >= argc) {
        eeh_cli_usage_error(argv[0], "option %s needs a value", name);
        return -1;
    }
    *value = argv[++*i];
    return 1;
}

int eeh_cli_default_out(char *dir, size_t n, const char *problem, const char *sub)
{
    int k = sub ? snprintf(dir, n, "%s/%s/%s", EEH_CLI_OUT_ROOT, problem, sub)
                : snprintf(dir, n, "%s/%s", EEH_CLI_OUT_ROOT, problem);
    return k < 0 || (size_t)k >= n ? -1 : 0;
}

void eeh_cli_print_usage(FILE *fp, const char *cmd)
{
    const eeh_cli_command *c = eeh_cli_find(cmd);
    if (c) fprintf(fp, "eeh %s: %s\n\n%s", c->name, c->summary, c->usage);
}

int eeh_cli_problem_arg(eeh_cli_problem *po, const char *cmd, int argc, char **argv, int *i)
{
    const char *v;
    int r = eeh_cli_value(argc, argv, i, "--set", &v);
    if (r < 0) return -1;
    if (r > 0) {
        const char **s = realloc(po->sets, (po->n_sets + 1) * sizeof *s);
        if (!s) {
            fprintf(stderr, "eeh: out of memory\n");
            return -1;
        }
        po->sets = s;
        po->sets[po->n_sets++] = v;
        return 1;
    }
    if (argv[*i][0] == '-' && argv[*i][1] != '\0') return 0;
    if (po->file) {
        eeh_cli_usage_error(cmd, "more than one problem file ('%s' and '%s')", po->file, argv[*i]);
        return -1;
    }
    po->file = argv[*i];
    return 1;
}

void eeh_cli_problem_free(eeh_cli_problem *po)
{
    free(po->sets);
    po->sets = NULL;
    po->n_sets = 0;
}

eeh_status eeh_cli_problem_load(const eeh_cli_problem *po, eeh_problem *pb, eeh_error *err)
{
    eeh_problem_init(pb);
    eeh_status st;
    if (po->file && (st = eeh_problem_read(pb, po->file, err)) != EEH_OK) return st;
    for (size_t k = 0; k < po->n_sets; k++)
        if ((st = eeh_problem_set(pb, po->sets[k], err)) != EEH_OK) return st;
    if (po->n_sets && (st = eeh_params_check(&pb->params, err)) != EEH_OK) {
        eeh_error_prefix(err, "after --set: ");
        return st;
    }
    return EEH_OK;
}

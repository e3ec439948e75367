/* commands.c: the ONE table of `eeh` subcommands. To add a command, write
 * cmd_NAME.c (a run function and a usage text), declare both in cli.h and
 * add a line here. */
#include <string.h>

#include "cli/cli.h"

const eeh_cli_command eeh_cli_commands[] = {
    {"simulate", eeh_cmd_simulate, "run one simulation; write the trace, the summary and plots", eeh_usage_simulate},
    {"keys", eeh_cmd_keys, "list every parameter key: unit, default, allowed range, meaning", eeh_usage_keys},
    {"modes", eeh_cmd_modes, "natural frequencies and mode shapes of the track and the lever", eeh_usage_modes},
    {"irregularity", eeh_cmd_irregularity, "generate and inspect the track irregularity of a problem",
     eeh_usage_irregularity},
    {NULL, NULL, NULL, NULL},
};

const eeh_cli_command *eeh_cli_find(const char *name)
{
    for (const eeh_cli_command *c = eeh_cli_commands; c->name; c++)
        if (strcmp(c->name, name) == 0) return c;
    return NULL;
}

/* cli.h: the `eeh` command's internals. Each subcommand lives in its own
 * cmd_NAME.c and is listed once in commands.c. Subcommands parse their
 * arguments and call the library; nothing else happens here. */
#ifndef EEH_CLI_H
#define EEH_CLI_H

#include <stddef.h>
#include <stdio.h>

#include "eeh/params.h"
#include "eeh/problem.h"
#include "eeh/sim.h"
#include "eeh/status.h"
#include "eeh/study.h"
#include <jansson.h>

/* Exit codes. */
enum { EEH_EXIT_OK = 0, EEH_EXIT_RUNTIME = 1, EEH_EXIT_INPUT = 2 };

typedef struct eeh_cli_command {
    const char *name;                   /* e.g. "simulate" */
    int (*run)(int argc, char **argv);  /* argv[0] is the command name */
    const char *summary;                /* one line for `eeh --help` */
    const char *usage;                  /* full text for `eeh help NAME` */
} eeh_cli_command;

/* The command table (commands.c), terminated by a {NULL} entry. */
extern const eeh_cli_command eeh_cli_commands[];
const eeh_cli_command *eeh_cli_find(const char *name);

/* The text of `eeh --help` (main.c). */
void eeh_cli_overview(FILE *fp);
/* The man page eeh(1) and the bash completion script, generated from the
 * help texts and the registry (gendoc.c; `eeh help --man`,
 * `eeh help --bash-completion`). Return an exit code. */
int eeh_cli_man(FILE *fp);
int eeh_cli_bash_completion(FILE *fp);

/* Subcommands. */
int eeh_cmd_simulate(int argc, char **argv);
int eeh_cmd_keys(int argc, char **argv);
int eeh_cmd_figures(int argc, char **argv);
int eeh_cmd_modes(int argc, char **argv);
int eeh_cmd_irregularity(int argc, char **argv);
int eeh_cmd_problems(int argc, char **argv);
extern const char eeh_usage_figures[], eeh_usage_problems[];
extern const char eeh_usage_simulate[], eeh_usage_keys[], eeh_usage_modes[], eeh_usage_irregularity[];

/* --- helpers (common.c) --- */

/* Print "eeh: MSG" as one line on stderr, control characters escaped
 * (\xNN). Every error of the command goes through here. */
void eeh_cli_print_error(const char *msg);
/* `--json -`: doc on stdout, flushed; errors "cannot write ... to stdout: strerror". */
eeh_status eeh_cli_stdout_json(const json_t *doc, eeh_error *err);
/* Print "eeh: MESSAGE" on stderr and return the exit code for st
 * (EEH_EXIT_INPUT for EEH_E_INPUT, else EEH_EXIT_RUNTIME). */
int eeh_cli_error(const eeh_error *err);
/* Print "eeh: CMD: printf-message (see `eeh help CMD`)" and return EEH_EXIT_INPUT. */
int eeh_cli_usage_error(const char *cmd, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* The ONE option parser of every command, on glibc's getopt_long: long
 * options by any unique prefix ("--pl" for --plot), "--name VALUE" and
 * "--name=VALUE", short options bundled ("-qj4"), "--" ends the options
 * (every later argument is an operand, even if it starts with '-'),
 * options and operands in any order (handled in the order given). -h and
 * --help (and its prefixes) print the command's usage on stdout.
 * A value that is a separate argument starting with "--" is a missing
 * value ("--out --resume"; give it as --out=--resume). Errors, one line
 * "eeh: CMD: ... (see `eeh help CMD`)": unknown option, ambiguous prefix
 * (naming the candidates), missing value, value given to a flag. */
typedef struct eeh_cli_opt {
    const char *name; /* long name without "--" */
    char letter;      /* short option letter, 0 = none */
    int value;        /* 1 = takes a VALUE */
} eeh_cli_opt;
/* Called for opts[k] with its value (NULL for a flag): 0 = ok, -1 = error
 * printed. */
typedef int (*eeh_cli_opt_fn)(void *user, int k, const char *value);
/* Called for each operand: 0 = ok, -1 = error printed. NULL: an operand is
 * refused ("unexpected argument 'ARG'"). */
typedef int (*eeh_cli_operand_fn)(void *user, const char *arg);
/* Parse argv[1..] (argv[0] is the command name) against opts[0..n-1].
 * Returns 0 = parsed, 1 = usage printed (exit 0), -1 = error printed
 * (exit EEH_EXIT_INPUT). */
int eeh_cli_parse(int argc, char **argv, const eeh_cli_opt *opts, size_t n, eeh_cli_opt_fn opt,
                  eeh_cli_operand_fn operand, void *user);
/* The width to format text for on fp: the terminal's columns when fp is a
 * terminal, else 80. */
int eeh_cli_width(FILE *fp);
/* `--style paper|screen` of the plots: *paper = 1 or 0, returns 1; else
 * prints the usage error and returns -1. */
int eeh_cli_style(const char *cmd, const char *value, int *paper);
/* Print text (words separated by blanks) on fp from column col (the
 * caller has already printed col columns of this line), wrapped before
 * column width, each continuation line indented by indent spaces; ends
 * the line. A word longer than a line is printed whole. */
void eeh_cli_wrap(FILE *fp, const char *text, int col, int indent, int width);
/* 1 if arg is -h or --help. */
int eeh_cli_is_help(const char *arg);
/* The working output folder of a command when --out is not given:
 * EEH_CLI_OUT_ROOT/<problem name>[/sub] relative to the current directory
 * (git-ignored; the committed references in results/ are written only by
 * .ci/regenerate-results, which passes --out results/<name>). sub may be
 * NULL. Returns 0, or -1 if it does not fit in n bytes. */
#define EEH_CLI_OUT_ROOT "out"
int eeh_cli_default_out(char *dir, size_t n, const char *problem, const char *sub);
/* Print the usage of a command to fp. */
void eeh_cli_print_usage(FILE *fp, const char *cmd);

/* Print every warning of a summary (eeh_summary_warnings) on stderr as
 * "eeh: warning: ...", one line each. */
void eeh_cli_warnings(const eeh_summary *s);

/* Plots need gnuplot. With wanted != 0 and no gnuplot in PATH: one line
 * "eeh: warning: gnuplot not found ..." on stderr and 0 (leave the plots
 * out, write everything else); else wanted. The one behaviour of every
 * command that plots (simulate --plot, irregularity, the studies). */
int eeh_cli_plots(int wanted);

/* Long runs. A track run is "long" when its plan (eeh_run_plan_get) has
 * at least EEH_CLI_LONG_STEPS output steps over all its runs or an
 * estimated wall time of EEH_CLI_LONG_SECONDS: it then says so on stderr
 * before it starts (steps, runs, DOFs, estimated seconds) unless quiet,
 * and shows its progress on stderr when that is a terminal. */
#define EEH_CLI_LONG_STEPS 1e6
#define EEH_CLI_LONG_SECONDS 10.0
typedef struct eeh_cli_progress {
    double t_start;  /* s, monotonic clock at the start */
    double t_shown;  /* s, when the line was last redrawn */
    int shown;       /* a progress line is on the terminal */
    const char *run; /* the run shown, and when it started (s) */
    double t_run;
} eeh_cli_progress;
/* Check the plan's limits (EEH_E_INPUT on a run that is too long) and
 * announce a long run; *show_progress = 1 when progress should be drawn
 * (long, not quiet, stderr a terminal). */
eeh_status eeh_cli_plan(const char *cmd, const eeh_params *p, int quiet, int *show_progress, eeh_error *err);
/* eeh_progress_fn drawing "eeh: RUN: 45 % (t = ... of ... s), ... ~N s left"
 * on stderr at most twice a second (ctx = eeh_cli_progress). */
void eeh_cli_progress_draw(void *ctx, const char *run, double t, double t_end);
/* Clear the progress line, if one is shown. */
void eeh_cli_progress_end(eeh_cli_progress *pr);

/* The problem options shared by the model commands: [PROBLEM] [--set k=v]... */
typedef struct eeh_cli_problem {
    const char *file;    /* NULL = built-in default */
    const char **sets;   /* "--set" values in order (argv pointers) */
    size_t n_sets;
} eeh_cli_problem;

/* A --set value (appended in order) and a positional PROBLEM ("more than
 * one problem file" refused): 0 = ok, -1 = error printed. */
int eeh_cli_problem_set(eeh_cli_problem *po, const char *value);
int eeh_cli_problem_file(eeh_cli_problem *po, const char *cmd, const char *arg);
void eeh_cli_problem_free(eeh_cli_problem *po);
/* Read the problem, apply the --set values in order, run the cross-key
 * checks. */
eeh_status eeh_cli_problem_load(const eeh_cli_problem *po, eeh_problem *pb, eeh_error *err);

/* The options every study command shares (study_args.c):
 *   [PROBLEM] --out DIR|--out=DIR --resume --quiet|-q --set KEY=VALUE...
 *   -j N|--jobs N --progress --format png|svg|pdf
 * o carries resume, quiet, sets, jobs, progress and plot_format for the
 * library (the caller sets out_dir, stop, ...). */
typedef struct eeh_cli_study {
    eeh_cli_problem po;   /* PROBLEM and the --set values */
    const char *out;      /* --out DIR; NULL = the command's default */
    eeh_study_options o;
} eeh_cli_study;
/* Parse argv[1..]; need_problem: PROBLEM is required. 0 = ok, 1 = usage
 * printed (exit 0), -1 = error printed (exit EEH_EXIT_INPUT); nothing to
 * free unless 0. */
int eeh_cli_study_args(eeh_cli_study *s, const char *cmd, int need_problem, int argc, char **argv);
void eeh_cli_study_free(eeh_cli_study *s);

#endif

/* cmd_study.h: the study commands (optimize, scan, pareto, calibrate, check). Each
 * returns the process exit status: 0 success, 1 failure (error, or a check
 * that does not hold), 2 usage, 130 interrupted (best-so-far report written). */
#ifndef EEH_CMD_STUDY_H
#define EEH_CMD_STUDY_H

int eeh_cmd_check(int argc, char **argv);

/* `eeh KIND ...` for every study kind of src/study/study.c's table: argv[0]
 * names the kind (cmd_optimize.c) */
int eeh_cmd_study(int argc, char **argv);

#endif

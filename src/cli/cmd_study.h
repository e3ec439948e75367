/* cmd_study.h: the study commands (optimize, scan, pareto, calibrate, check). Each
 * returns the process exit status: 0 success, 1 failure (error, or a check
 * that does not hold), 2 usage, 130 interrupted (best-so-far report written). */
#ifndef EEH_CMD_STUDY_H
#define EEH_CMD_STUDY_H

int eeh_cmd_optimize(int argc, char **argv);
int eeh_cmd_scan(int argc, char **argv);
int eeh_cmd_pareto(int argc, char **argv);
int eeh_cmd_check(int argc, char **argv);
int eeh_cmd_calibrate(int argc, char **argv);

/* shared by the three study runners (cmd_optimize.c) */
enum { EEH_CMD_OPTIMIZE, EEH_CMD_SCAN, EEH_CMD_PARETO, EEH_CMD_CALIBRATE };
int eeh_cmd_study_run(int which, int argc, char **argv);

#endif

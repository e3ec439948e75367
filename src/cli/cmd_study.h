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
/* `eeh KIND ...` of the study kind named kind (src/study/study.c's table) */
int eeh_cmd_study_run(const char *kind, int argc, char **argv);

#endif

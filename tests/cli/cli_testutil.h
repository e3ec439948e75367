/* cli_testutil.h: running the eeh binary from the cli tests. */
#ifndef EEH_CLI_TESTUTIL_H
#define EEH_CLI_TESTUTIL_H

#include <check.h>
#include <fcntl.h>
#include <stdarg.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "io/io_testutil.h"

typedef struct run_result {
    int code;   /* exit status */
    char *out;  /* stdout */
    char *err;  /* stderr */
} run_result;

/* Run EEH_BIN with the NULL-terminated arguments in directory cwd
 * (created); path_env replaces PATH when not NULL. */
static inline run_result run_eeh(const char *cwd, const char *path_env, ...)
{
    const char *argv[32] = {EEH_BIN};
    int argc = 1;
    va_list ap;
    va_start(ap, path_env);
    const char *a;
    while ((a = va_arg(ap, const char *)) && argc < 31) argv[argc++] = a;
    va_end(ap);
    argv[argc] = NULL;
    eeh_mkdir_p(cwd, NULL);
    char outp[4200], errp[4200];
    snprintf(outp, sizeof outp, "%s/../%s.stdout", cwd, strrchr(cwd, '/') + 1);
    snprintf(errp, sizeof errp, "%s/../%s.stderr", cwd, strrchr(cwd, '/') + 1);
    pid_t pid = fork();
    if (pid == 0) {
        int fo = open(outp, O_WRONLY | O_CREAT | O_TRUNC, 0644), fe = open(errp, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        dup2(fo, 1);
        dup2(fe, 2);
        if (chdir(cwd) != 0) _exit(99);
        if (path_env) setenv("PATH", path_env, 1);
        execv(EEH_BIN, (char *const *)argv);
        _exit(98);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    run_result r = {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_text(outp), read_text(errp)};
    return r;
}

static inline void run_free(run_result *r)
{
    free(r->out);
    free(r->err);
}

/* stderr is exactly one line "eeh: ..." containing needle. */
static inline void one_line_error(const run_result *r, const char *needle)
{
    ck_assert_msg(strncmp(r->err, "eeh: ", 5) == 0, "stderr: '%s'", r->err);
    size_t n = strlen(r->err);
    ck_assert_msg(n > 0 && r->err[n - 1] == '\n' && strchr(r->err, '\n') == r->err + n - 1, "not one line: '%s'",
                  r->err);
    ck_assert_msg(strstr(r->err, needle), "stderr '%s' lacks '%s'", r->err, needle);
}

#endif

/* eeh/status.h: status codes and the caller-owned error record.
 *
 * Every fallible function in libeeh returns an eeh_status and, on failure,
 * writes a one-line message into an eeh_error the caller owns. There is no
 * global error state, so several simulations may run in parallel threads. */
#ifndef EEH_STATUS_H
#define EEH_STATUS_H

#ifdef __cplusplus
extern "C" {
#endif

typedef enum eeh_status {
    EEH_OK = 0,
    EEH_E_INPUT = 1,    /* bad input: unknown key, malformed or out-of-range value */
    EEH_E_IO = 2,       /* a file could not be read or written */
    EEH_E_DIVERGED = 3, /* the simulation produced non-finite or runaway values */
    EEH_E_SOLVER = 4,   /* a numerical library reported failure */
    EEH_E_NOMEM = 5,    /* allocation failed */
    EEH_E_INTERRUPTED = 6 /* stopped on request (Ctrl-C) */
} eeh_status;

#define EEH_ERROR_LEN 512

typedef struct eeh_error {
    eeh_status status;
    char msg[EEH_ERROR_LEN]; /* one line, no trailing newline */
} eeh_error;

/* Record a failure (printf-style). Returns st so callers can write
 * `return eeh_fail(err, EEH_E_INPUT, "...")`. err may be NULL. */
eeh_status eeh_fail(eeh_error *err, eeh_status st, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* Prefix an existing message, e.g. with "file.ini:12: ". */
void eeh_error_prefix(eeh_error *err, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

const char *eeh_status_name(eeh_status st);

#ifdef __cplusplus
}
#endif
#endif

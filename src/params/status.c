/* status.c: the caller-owned error record. */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "eeh/status.h"

eeh_status eeh_fail(eeh_error *err, eeh_status st, const char *fmt, ...)
{
    if (err) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err->msg, sizeof err->msg, fmt, ap);
        va_end(ap);
        err->status = st;
    }
    return st;
}

void eeh_error_prefix(eeh_error *err, const char *fmt, ...)
{
    if (!err) return;
    char pre[EEH_ERROR_LEN], old[EEH_ERROR_LEN];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(pre, sizeof pre, fmt, ap);
    va_end(ap);
    memcpy(old, err->msg, sizeof old);
    size_t lp = strnlen(pre, sizeof pre - 1), lo = strnlen(old, sizeof old - 1);
    if (lp > sizeof err->msg - 1) lp = sizeof err->msg - 1;
    if (lo > sizeof err->msg - 1 - lp) lo = sizeof err->msg - 1 - lp;
    memcpy(err->msg, pre, lp);
    memcpy(err->msg + lp, old, lo);
    err->msg[lp + lo] = '\0';
}

const char *eeh_status_name(eeh_status st)
{
    switch (st) {
    case EEH_OK: return "ok";
    case EEH_E_INPUT: return "input";
    case EEH_E_IO: return "io";
    case EEH_E_DIVERGED: return "diverged";
    case EEH_E_SOLVER: return "solver";
    case EEH_E_NOMEM: return "nomem";
    case EEH_E_INTERRUPTED: return "interrupted";
    }
    return "unknown";
}

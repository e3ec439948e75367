/* eeh/io.h: atomic output files and output directories.
 *
 * Every file eeh writes goes first to a temporary name in the target's own
 * directory ("DIR/.NAME.tmp.XXXXXX", made with mkstemp) and is renamed over
 * the target only once it is complete, so a reader never sees a half-written
 * file and a failure leaves the old file (or nothing) in place.
 *
 * A commit group does this for several files at once: all temporary files
 * are written first, and only if every one of them succeeded are they all
 * renamed. Directories the group had to create are removed again when the
 * group is aborted (if still empty), so a failed command leaves no trace.
 *
 * While a group is open, SIGINT, SIGTERM and SIGHUP are blocked in the
 * calling thread (and restored by finish/abort), so Ctrl-C during writing
 * takes effect just after the group is finished or aborted and never leaves
 * temporary files behind. Always end a group with eeh_commit_finish or
 * eeh_commit_abort.
 *
 * Only regular files (and new paths) are replaced: a symlink is followed to
 * its target, which is replaced; a FIFO, a character device or /dev/stdout
 * (/dev/stderr, /dev/fd/N) is written into by eeh_commit_finish after every
 * rename succeeded (from a temporary file in $TMPDIR), never replaced; a
 * block device or a socket is refused by eeh_commit_open (src/io/atomic.c). */
#ifndef EEH_IO_H
#define EEH_IO_H

#include <stddef.h>
#include <stdio.h>
#include "eeh/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define EEH_IO_PATH_MAX 4096

typedef struct eeh_commit_item eeh_commit_item;

typedef struct eeh_commit {
    eeh_commit_item *items;   /* files of the group, in the order added */
    size_t n_items, cap_items;
    char **dirs;              /* directories this group created, outermost first */
    size_t n_dirs, cap_dirs;
    int sync;                 /* 1: fsync each file before the rename (default 0) */
    int failed;               /* an open/reserve failed: finish will abort */
    /* the thread's signal mask before eeh_commit_begin: a sigset_t, held as
     * bytes so that this header needs no POSIX type and compiles as strict
     * C11 (src/io/atomic.c asserts that a sigset_t fits) */
    union {
        unsigned char bytes[128];
        long double align_ld;
        void *align_p;
        unsigned long long align_u;
    } saved_mask;
} eeh_commit;

/* Start a group (blocks SIGINT/SIGTERM/SIGHUP in this thread). */
void eeh_commit_begin(eeh_commit *g);
/* Add the file PATH to the group: creates missing parent directories and a
 * temporary file next to PATH, opened for writing in *fp (owned by the
 * group: do not fclose it). */
eeh_status eeh_commit_open(eeh_commit *g, const char *path, FILE **fp, eeh_error *err);
/* Like eeh_commit_open, but the temporary file is created empty and closed;
 * its name is written to tmp (size n) for another program to fill. */
eeh_status eeh_commit_reserve(eeh_commit *g, const char *path, char *tmp, size_t n, eeh_error *err);
/* The temporary name of the group's file for target path. */
eeh_status eeh_commit_tmpname(const eeh_commit *g, const char *path, char *tmp, size_t n, eeh_error *err);
/* Close every file (checking write errors), optionally fsync, and rename
 * them all over their targets. All or nothing: on any failure, also a
 * rename failing after others succeeded (a target that became a directory,
 * a full or read-only directory), every file already renamed is put back
 * as it was (the file it replaced restored, or removed if it is new; old
 * files are kept under a hard-link backup name until the group is
 * through), every temporary file and every directory the group created
 * is removed, and the error names the file and the reason. The group is
 * finished either way. A target that is a directory already fails at
 * eeh_commit_open/reserve. */
eeh_status eeh_commit_finish(eeh_commit *g, eeh_error *err);
/* A writer failed on fp, a stream of g (say "cannot write CSV: No space
 * left on device"): put the file's name in front of the message, "cannot
 * write 'PATH': ...", so that every I/O error names its path and reason.
 * Does nothing if fp is not one of g's streams. Returns err->status. */
eeh_status eeh_commit_blame(const eeh_commit *g, const FILE *fp, eeh_error *err);
/* Remove every temporary file and created directory; nothing is renamed. */
void eeh_commit_abort(eeh_commit *g);

/* A savepoint of a group, for optional parts of an output (a plot that may
 * fail because gnuplot is missing): eeh_commit_rollback drops every file
 * added since the mark (closing and removing its temporary file), removes
 * the directories created since then (if empty) and restores the failure
 * state of the mark, so the rest of the group can still be finished. */
typedef struct eeh_commit_mark {
    size_t n_items, n_dirs; /* sizes of the group at the mark */
    int failed;             /* its failure state at the mark */
} eeh_commit_mark;
eeh_commit_mark eeh_commit_save(const eeh_commit *g);
void eeh_commit_rollback(eeh_commit *g, eeh_commit_mark mark);

/* Write one file atomically: calls write(fp, ctx, err) on a temporary file
 * and renames it over path only if write returned EEH_OK. */
typedef eeh_status (*eeh_write_fn)(FILE *fp, void *ctx, eeh_error *err);
eeh_status eeh_write_atomic(const char *path, eeh_write_fn write, void *ctx, eeh_error *err);

#ifdef __cplusplus
}
#endif
#endif

/* eeh/evaluate.h: one design evaluation = the run the parameters describe
 * plus its companion runs (the PAF reference with the same harvester on the
 * rail, and the same problem without the EEH), reduced to an eeh_summary.
 *
 * An evaluator caches companion runs that do not depend on the lever (the
 * no-EEH run also drives the one-way fast path), so a study that varies
 * only lever or harvester keys pays for them once. One evaluator per
 * thread. Evaluators made with eeh_evaluator_create keep their own last
 * two companion runs; evaluators made with eeh_evaluator_create_shared on
 * one eeh_companions store share its runs (thread-safe): every distinct
 * companion run is computed once, whichever thread asks first, and a
 * thread asking for a run in progress waits for it. */
#ifndef EEH_EVALUATE_H
#define EEH_EVALUATE_H

#include <stdint.h>

#include "eeh/params.h"
#include "eeh/sim.h"
#include "eeh/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct eeh_evaluator eeh_evaluator;
typedef struct eeh_companions eeh_companions;

eeh_status eeh_evaluator_create(eeh_evaluator **out, eeh_error *err);
void eeh_evaluator_destroy(eeh_evaluator *ev);

/* Report the progress of every run's time loop to fn (NULL = none); a
 * companion run reports to the evaluator that computes it. */
void eeh_evaluator_set_progress(eeh_evaluator *ev, eeh_progress_fn fn, void *ctx);

/* A store of companion runs for evaluators of several threads. max_runs
 * bounds the runs kept (0 = no bound; a run held by an evaluation is never
 * dropped, the least recently used others are); a no-EEH run keeps its
 * trace (the one-way drive: channels x samples doubles). Destroy it after
 * every evaluator using it. */
eeh_status eeh_companions_create(eeh_companions **out, size_t max_runs, eeh_error *err);
void eeh_companions_destroy(eeh_companions *c);
/* Companion runs computed so far, and requests answered from the store. */
void eeh_companions_counts(eeh_companions *c, long *runs, long *hits);
/* An evaluator on the store cc (cc NULL = eeh_evaluator_create). */
eeh_status eeh_evaluator_create_shared(eeh_evaluator **out, eeh_companions *cc, eeh_error *err);
/* Companion runs this evaluator's eeh_evaluate calls computed so far (not
 * the ones its store already had, nor those of other evaluators); read it
 * between calls, on the thread that makes them. */
long eeh_evaluator_companion_runs(const eeh_evaluator *ev);

/* ---- companion runs shared between processes (the MPI backend) ----
 * A store in another process cannot be shared, but its finished runs can:
 * a two-way evaluation takes only the summary of its companion runs, a
 * one-way evaluation the no-EEH run's summary and trace (its drive). So
 * one process computes a run, and the others put it into their stores; an
 * evaluation needing the run then finds it there, and the numbers are
 * those of computing it (every run is deterministic). */
enum {
    EEH_COMPANION_NOEEH = 0,     /* the no-EEH run (eeh.mount = none), its summary */
    EEH_COMPANION_REFERENCE = 1, /* the PAF reference (eeh.mount = rail), its summary */
    EEH_COMPANION_DRIVE = 2      /* the no-EEH run with its trace: one-way coupling's drive */
};

/* The companion runs an eeh_evaluate of p needs, into kinds[0..return)
 * (EEH_COMPANION_*): two-way (or a rail harvester) the no-EEH run and,
 * with eeh.mount = lever, the PAF reference; one-way the drive; none for
 * eeh.mount = none, run kinds shaker and analytic. */
int eeh_companions_shareable(const eeh_params *p, int kinds[2]);
/* A key of companion run `kind` of p: equal for two parameter sets that
 * have the same run (a hash: confirm with eeh_companions_find). */
uint64_t eeh_companion_key(const eeh_params *p, int kind);
/* Companion run `kind` of p, from ev's store or computed now (and kept
 * there): its summary in *s. */
eeh_status eeh_companion_run(eeh_evaluator *ev, const eeh_params *p, int kind, eeh_summary *s, eeh_error *err);
/* 1 if c holds companion run `kind` of p, finished (its summary in *s;
 * s may be NULL); else 0. */
int eeh_companions_find(eeh_companions *c, const eeh_params *p, int kind, eeh_summary *s);
/* Put the summary s of companion run `kind` of p (not a drive), computed
 * elsewhere, into c (nothing if c has that run already). Counted neither
 * as a run nor a hit. */
eeh_status eeh_companions_put(eeh_companions *c, const eeh_params *p, int kind, const eeh_summary *s,
                              eeh_error *err);
/* Companion run `kind` of p as bytes for another process running the
 * same eeh (*buf: malloc'd, *len bytes; the summary, and a drive's trace);
 * EEH_E_INPUT if c does not hold it. */
eeh_status eeh_companions_export(eeh_companions *c, const eeh_params *p, int kind, void **buf, size_t *len,
                                 eeh_error *err);
/* Put the run eeh_companions_export wrote for the same p and kind into c
 * (nothing if c has it already); EEH_E_INPUT for bytes that are not such
 * an export. */
eeh_status eeh_companions_import(eeh_companions *c, const eeh_params *p, int kind, const void *buf, size_t len,
                                 eeh_error *err);

/* Evaluate; tr (may be NULL) receives the main run's trace (one-way: the
 * lever run's channels; shaker: the magnet's). ev may be NULL for run kinds
 * shaker and analytic, which have no companion runs. On failure
 * (EEH_E_DIVERGED, ...) the summary is undefined and err says why. */
eeh_status eeh_evaluate(eeh_evaluator *ev, const eeh_params *p, eeh_trace *tr, eeh_summary *s, eeh_error *err);

/* eeh_evaluate, and also the trace of the same problem without the EEH
 * (the no-EEH companion run, eeh.mount = none, same time steps) in
 * tr_noeeh (may be NULL; a copy, owned by the caller: eeh_trace_destroy). It is
 * left empty (n_samples = 0) when the evaluation has no such run: eeh.mount =
 * none (tr itself is then the run without EEH), run kinds shaker and
 * analytic. With one-way coupling it is the run that drove the lever. */
eeh_status eeh_evaluate_traces(eeh_evaluator *ev, const eeh_params *p, eeh_trace *tr, eeh_trace *tr_noeeh,
                               eeh_summary *s, eeh_error *err);

#ifdef __cplusplus
}
#endif
#endif

/* study/core/scenario.h: designing for service (not public).
 *
 * A study with scenarios evaluates every design under each scenario (the
 * base parameters, then the design variables, then the scenario's override
 * list) and reduces the figures over the scenarios with the objective's and
 * each constraint's aggregate (eeh_study_aggregate). The reduction is one
 * eeh_summary, so the engine's cache, journal, resume and every runner
 * (optimize, scan, pareto) see an ordinary design evaluation:
 *   - the objective figure (and every figure no constraint names) is the
 *     objective's aggregate;
 *   - a constrained figure is its constraint's aggregate;
 *   - energy_per_day = trains_per_day x energy and power_day_mean =
 *     energy_per_day / 86400 s are filled per scenario when [traffic]
 *     gives trains per day, so their mean aggregate is the traffic-weighted
 *     daily energy.
 * The scenarios of a design are separate jobs of the study's backend
 * (study/core/backend.h: one STUDY_JOB_SCENARIO each, run by study_scen_job on
 * any worker), reduced by the engine in scenario order, so the numbers do
 * not depend on the backend or the worker count. */
#ifndef EEH_STUDY_SCENARIO_H
#define EEH_STUDY_SCENARIO_H

#include "eeh/evaluate.h"
#include "eeh/problem.h"
#include "eeh/study.h"
#include "study/core/overrides.h"

/* spec.c: sections handled here */
int study_scen_section(const char *section);
/* "mean", "min", "max", "quantile:P", "cvar:A", "worst" (constraint only) */
eeh_status study_aggregate_parse(const char *file, const eeh_problem_entry *en, int constraint, int *agg, double *p,
                                 eeh_error *err);
/* After the loop over entries: build st->scen from [scenario NAME],
 * [scenarios] and [traffic], check them against the variables and the
 * aggregates. */
eeh_status study_scen_build(eeh_study *st, const eeh_problem *pb, const char *file, eeh_error *err);
/* "mean", "quantile:0.1", ... */
void study_aggregate_text(int agg, double p, char *buf, size_t n);

/* w[j] = weight of scenario j / the sum of all weights, for j < st->n_scen,
 * without overflow or underflow for any finite weights > 0 (each is divided
 * by the largest first: two weights of 1e308, or of 1e-300, give 0.5 each).
 * The one place scenario weights are normalised. */
void study_scen_weights(const eeh_study *st, double *w);

/* Reduce v[0..n) with normalised weights w. worst_high: the high values are
 * the bad ones (cvar). */
double study_aggregate(int agg, double p, int worst_high, const double *v, const double *w, size_t n);

/* The evaluation of one design over the scenarios. */
typedef struct study_scen study_scen;
/* eval/user: the study's replacement of eeh_evaluate (may be NULL). */
eeh_status study_scen_create(study_scen **out, const eeh_study *st, eeh_study_eval_fn eval,
                             void *user, eeh_error *err);
void study_scen_destroy(study_scen *sc);
size_t study_scen_count(const study_scen *sc); /* st->n_scen */
/* One job of the backend's runner (study/core/backend.h): the evaluation of p
 * (a design's parameters, with its scenario's overrides already applied:
 * study_runner_params), with the [traffic] figures, on the evaluator ev.
 * Thread-safe for distinct ev. */
eeh_status study_scen_job(const study_scen *sc, eeh_evaluator *ev, const eeh_params *p, eeh_summary *s, eeh_error *err);
/* Reduce per-scenario summaries into s: each figure with its aggregate. */
void study_scen_reduce(const eeh_study *st, const eeh_summary *per, eeh_summary *s);
/* The [traffic] figures of one run's summary with parameters p
 * (energy_per_day, power_day_mean, the device's per-day figures from
 * st->trains_per_day; nothing without [traffic]): the scenario jobs', and
 * each run of a calibration target. */
void study_scen_traffic(const eeh_study *st, const eeh_params *p, eeh_summary *s);
/* The parameters of scenario j for the design parameters p. */
eeh_status study_scen_params(const study_scen *sc, size_t j, const eeh_params *p, eeh_params *out, eeh_error *err);

#endif

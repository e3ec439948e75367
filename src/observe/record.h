/* record.h: what is recorded each output sample, and the metrics over the
 * evaluation window (internal). */
#ifndef EEH_OBSERVE_RECORD_H
#define EEH_OBSERVE_RECORD_H

#include "eeh/sim.h"
#include "model/model.h"
#include "observe/channels.h"
#include "solve/integrator.h"

typedef struct eeh_recorder {
    const eeh_model *m;
    eeh_trace *tr;
    /* column indices */
    int c_t, c_x, c_z, c_v, c_a, c_F, c_r, c_body, c_pad, c_ztip, c_vtip, c_Fh, c_P;
    int c_zs, c_vs, c_as;      /* slab (coil, hinge) motion; -1 over rigid ground */
    int c_I, c_Uoc, c_Ul, c_M; /* coil current, voltages, lever max moment; -1 without */
    int c_Mh;                  /* signed hinge moment (the fatigue figures); -1 without */
    int c_Vst;                 /* storage voltage behind the bridge; -1 without */
    double store_v[EEH_MAX_EEH]; /* V, the integrator's storage voltages (eeh_model.store_v) */
    size_t base_dof;          /* the slab (base of the seat nearest to the observation point) */
    const eeh_attachment *eeh; /* the harvester recorded, NULL without */
    int c_e[EEH_MAX_EEH][EEH_CH_COUNT]; /* column of channel EEH_CH_* of harvester k (k = 0: the ones above); -1 without */
    int failed; /* out of memory */
    eeh_progress_fn progress; /* optional, called every EEH_PROGRESS_STEPS samples */
    void *progress_ctx;
    const char *progress_run;
    size_t n_sampled;
} eeh_recorder;

/* Define the channels of the model's run; tr is emptied. */
int eeh_recorder_init(eeh_recorder *rec, const eeh_model *m, eeh_trace *tr);
/* Point every name and unit of tr (strings of any lifetime, e.g. a trace
 * received from another process) to the static string of the same text
 * that eeh_recorder_init uses, as eeh_trace asks; -1 if one is not a name
 * or unit a recorder gives (tr then partly converted). */
int eeh_recorder_static_names(eeh_trace *tr);
/* The observer callback for the integrators (ctx = eeh_recorder *). */
int eeh_recorder_sample(void *ctx, double t, const double *q, const double *v, const double *a, const double *P,
                        const eeh_cgeom *g);
/* Vehicle-track and harvester figures over the model's window. */
void eeh_recorder_metrics(const eeh_recorder *rec, eeh_summary *s);

#endif

/* attach.c: the list of attachments a problem asks for, and the table of
 * the kinds eeh.mount names (see attach.h): the one place that reads the
 * key's value. */
#include "model/attach.h"

#include <stdlib.h>

#include "model/model.h"

/* The kinds, each defined in its own file (a new kind: its file, its line
 * here and its row below, and its eeh.mount value in the registry). */
extern const eeh_attach_ops eeh_lever_ops;          /* lever.c: the elastic lever with the harvester at its far end */
extern const eeh_attach_ops eeh_rail_harvester_ops; /* lever.c: the harvester directly on the rail (the PAF reference) */

/* eeh.mount's values and their kinds (EEH_MOUNT_NONE: no row, no EEH) */
static const struct {
    int mount; /* eeh_mount (eeh_params.mount is an int) */
    const eeh_attach_ops *kind;
} kinds[] = {
    {EEH_MOUNT_LEVER, &eeh_lever_ops},
    {EEH_MOUNT_RAIL, &eeh_rail_harvester_ops},
};

const eeh_attach_ops *eeh_attach_kind(const eeh_params *p)
{
    for (size_t i = 0; i < sizeof kinds / sizeof kinds[0]; i++)
        if (kinds[i].mount == p->mount) return kinds[i].kind;
    return NULL;
}

void eeh_attach_set_kind(eeh_params *p, const eeh_attach_ops *kind)
{
    p->mount = EEH_MOUNT_NONE;
    for (size_t i = 0; i < sizeof kinds / sizeof kinds[0]; i++)
        if (kinds[i].kind == kind) p->mount = kinds[i].mount;
}

/* the kind of p's EEH on the track, NULL without one */
static const eeh_attach_ops *track_kind(const eeh_params *p)
{
    return p->run_kind == EEH_RUN_TRACK ? eeh_attach_kind(p) : NULL;
}

size_t eeh_attach_ndof(const eeh_params *p)
{
    const eeh_attach_ops *k = track_kind(p);
    return k ? k->ndof(p) : 0;
}

unsigned eeh_attach_features(const eeh_params *p)
{
    const eeh_attach_ops *k = eeh_attach_kind(p);
    return k && k->features ? k->features(p) : 0;
}

int eeh_attach_oneway(const eeh_params *p)
{
    const eeh_attach_ops *k = track_kind(p);
    return k && k->alone && p->coupling == EEH_COUPLING_ONE_WAY;
}

int eeh_attach_runs(const eeh_params *p, int *full)
{
    const eeh_attach_ops *k = eeh_attach_kind(p);
    int runs = !k ? 1 : eeh_attach_oneway(p) ? 2 : k->reference ? 3 : 2;
    *full = eeh_attach_oneway(p) ? 1 : runs;
    return runs;
}

eeh_status eeh_attach_alone(const eeh_params *p, eeh_model **out, eeh_error *err)
{
    *out = NULL;
    const eeh_attach_ops *k = eeh_attach_kind(p);
    if (!k || !k->alone)
        return eeh_fail(err, EEH_E_INPUT,
                        "key 'eeh.mount': the one-way path needs a kind with a model alone (allowed: lever), not %s",
                        k ? k->kind : "none");
    return k->alone(p, out, err);
}

eeh_status eeh_attach_list(const eeh_params *p, eeh_attachment **at, size_t *n, eeh_error *err)
{
    *at = NULL;
    *n = 0;
    const eeh_attach_ops *kind = track_kind(p);
    if (!kind) return EEH_OK;
    double xo[EEH_MAX_EEH];
    int ne = eeh_params_eeh_offsets(p, xo);
    eeh_attachment *a = calloc((size_t)ne, sizeof *a);
    if (!a) return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    for (int e = 0; e < ne; e++) {
        a[e].ops = kind;
        a[e].x = e ? p->obs_offset + xo[e] : p->obs_offset;
    }
    *at = a;
    *n = (size_t)ne;
    return EEH_OK;
}

const eeh_attachment *eeh_model_harvester(const eeh_model *m)
{
    for (size_t i = 0; i < m->n_att; i++)
        if (m->att[i].ops->sample) return &m->att[i];
    return NULL;
}

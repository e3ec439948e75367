/* lever.c: the EEH in the assembled system: the harvester directly on the
 * rail (the PAF reference, eeh.mount = rail) and the elastic lever. */
#include "model/lever.h"

#include "model/model.h"

double eeh_harvester_Cl(const eeh_params *p)
{
    if (p->Bl > 0) return p->Bl * p->Bl / (p->R_internal + p->R_load);
    return p->Cl;
}

size_t eeh_lever_ndof(const eeh_params *p)
{
    (void)p;
    return 0;
}

eeh_status eeh_lever_assemble(eeh_model *m, eeh_error *err)
{
    const eeh_params *p = &m->p;
    if (p->run_kind != EEH_RUN_TRACK || p->mount == EEH_MOUNT_NONE) return EEH_OK;
    if (p->mount == EEH_MOUNT_RAIL) {
        /* coil fixed to the slab share of the nearest support (or ground),
         * magnet moving with the rail at the observation point */
        size_t rail = m->node_dof[m->obs_node];
        m->tip_dof = rail;
        m->Cl = eeh_harvester_Cl(p);
        size_t d[2] = {rail, m->coil_dof};
        double g[2] = {1.0, -1.0};
        eeh_add_link(m, m->C, d, g, 2, m->Cl);
        return EEH_OK;
    }
    return eeh_fail(err, EEH_E_INPUT, "key 'eeh.mount' = lever: the lever model is not built yet");
}

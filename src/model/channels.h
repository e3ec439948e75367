/* channels.h: the quantities recorded of each harvester of a model
 * (internal), EEH_CH_*, in the order of a trace's columns; EEH_CH_COUNT
 * is what a harvester adds to a run (the trace-size plan, assemble.c).
 * Their names and units are the recorder's (observe/channels.h): the ids
 * live here, below both, so that model/ includes nothing of observe/
 * (before: model -> observe -> solve -> model, an include-only circle). */
#ifndef EEH_MODEL_CHANNELS_H
#define EEH_MODEL_CHANNELS_H

enum {
    EEH_CH_Z_RAIL = 0, EEH_CH_V_RAIL, EEH_CH_A_RAIL, EEH_CH_Z_SLAB, EEH_CH_V_SLAB, EEH_CH_A_SLAB,
    EEH_CH_Z_TIP, EEH_CH_V_TIP, EEH_CH_F_HARVESTER, EEH_CH_P_ELECTRIC, EEH_CH_I_COIL, EEH_CH_U_OC,
    EEH_CH_U_LOAD, EEH_CH_M_LEVER, EEH_CH_M_HINGE, EEH_CH_V_STORE, EEH_CH_COUNT
};

#endif

/* channels.h: the channel names of harvester k = 2..EEH_MAX_EEH of an
 * array (internal; the first harvester's channels keep their names, z_tip,
 * P_electric, ...). Names are static strings, as eeh_trace asks: the
 * table is written out (tests/observe/test_record.c checks it against
 * EEH_MAX_EEH). Generated text; the order of EEH_CH_* (model/channels.h)
 * is that of the columns. */
#ifndef EEH_OBSERVE_CHANNELS_H
#define EEH_OBSERVE_CHANNELS_H

#include "eeh/params.h"
#include "model/channels.h" /* EEH_CH_*: the channels a harvester records, in column order */

/* unit of each EEH_CH_* channel */
static const char *const eeh_ch_unit[EEH_CH_COUNT] = {"m", "m/s", "m/s^2", "m", "m/s", "m/s^2", "m",
                                                      "m/s", "N", "W", "A", "V", "V", "N m", "N m", "V"};

/* eeh_ch_name[c][k]: channel c of harvester k + 1 (k = 0: the first harvester's name) */
static const char *const eeh_ch_name[EEH_CH_COUNT][EEH_MAX_EEH] = {
    {"z_rail", "z_rail_2", "z_rail_3", "z_rail_4", "z_rail_5", "z_rail_6", "z_rail_7", "z_rail_8", "z_rail_9",
     "z_rail_10", "z_rail_11", "z_rail_12", "z_rail_13", "z_rail_14", "z_rail_15", "z_rail_16", "z_rail_17",
     "z_rail_18", "z_rail_19", "z_rail_20", "z_rail_21", "z_rail_22", "z_rail_23", "z_rail_24", "z_rail_25",
     "z_rail_26", "z_rail_27", "z_rail_28", "z_rail_29", "z_rail_30", "z_rail_31", "z_rail_32"},
    {"v_rail", "v_rail_2", "v_rail_3", "v_rail_4", "v_rail_5", "v_rail_6", "v_rail_7", "v_rail_8", "v_rail_9",
     "v_rail_10", "v_rail_11", "v_rail_12", "v_rail_13", "v_rail_14", "v_rail_15", "v_rail_16", "v_rail_17",
     "v_rail_18", "v_rail_19", "v_rail_20", "v_rail_21", "v_rail_22", "v_rail_23", "v_rail_24", "v_rail_25",
     "v_rail_26", "v_rail_27", "v_rail_28", "v_rail_29", "v_rail_30", "v_rail_31", "v_rail_32"},
    {"a_rail", "a_rail_2", "a_rail_3", "a_rail_4", "a_rail_5", "a_rail_6", "a_rail_7", "a_rail_8", "a_rail_9",
     "a_rail_10", "a_rail_11", "a_rail_12", "a_rail_13", "a_rail_14", "a_rail_15", "a_rail_16", "a_rail_17",
     "a_rail_18", "a_rail_19", "a_rail_20", "a_rail_21", "a_rail_22", "a_rail_23", "a_rail_24", "a_rail_25",
     "a_rail_26", "a_rail_27", "a_rail_28", "a_rail_29", "a_rail_30", "a_rail_31", "a_rail_32"},
    {"z_slab", "z_slab_2", "z_slab_3", "z_slab_4", "z_slab_5", "z_slab_6", "z_slab_7", "z_slab_8", "z_slab_9",
     "z_slab_10", "z_slab_11", "z_slab_12", "z_slab_13", "z_slab_14", "z_slab_15", "z_slab_16", "z_slab_17",
     "z_slab_18", "z_slab_19", "z_slab_20", "z_slab_21", "z_slab_22", "z_slab_23", "z_slab_24", "z_slab_25",
     "z_slab_26", "z_slab_27", "z_slab_28", "z_slab_29", "z_slab_30", "z_slab_31", "z_slab_32"},
    {"v_slab", "v_slab_2", "v_slab_3", "v_slab_4", "v_slab_5", "v_slab_6", "v_slab_7", "v_slab_8", "v_slab_9",
     "v_slab_10", "v_slab_11", "v_slab_12", "v_slab_13", "v_slab_14", "v_slab_15", "v_slab_16", "v_slab_17",
     "v_slab_18", "v_slab_19", "v_slab_20", "v_slab_21", "v_slab_22", "v_slab_23", "v_slab_24", "v_slab_25",
     "v_slab_26", "v_slab_27", "v_slab_28", "v_slab_29", "v_slab_30", "v_slab_31", "v_slab_32"},
    {"a_slab", "a_slab_2", "a_slab_3", "a_slab_4", "a_slab_5", "a_slab_6", "a_slab_7", "a_slab_8", "a_slab_9",
     "a_slab_10", "a_slab_11", "a_slab_12", "a_slab_13", "a_slab_14", "a_slab_15", "a_slab_16", "a_slab_17",
     "a_slab_18", "a_slab_19", "a_slab_20", "a_slab_21", "a_slab_22", "a_slab_23", "a_slab_24", "a_slab_25",
     "a_slab_26", "a_slab_27", "a_slab_28", "a_slab_29", "a_slab_30", "a_slab_31", "a_slab_32"},
    {"z_tip", "z_tip_2", "z_tip_3", "z_tip_4", "z_tip_5", "z_tip_6", "z_tip_7", "z_tip_8", "z_tip_9", "z_tip_10",
     "z_tip_11", "z_tip_12", "z_tip_13", "z_tip_14", "z_tip_15", "z_tip_16", "z_tip_17", "z_tip_18", "z_tip_19",
     "z_tip_20", "z_tip_21", "z_tip_22", "z_tip_23", "z_tip_24", "z_tip_25", "z_tip_26", "z_tip_27", "z_tip_28",
     "z_tip_29", "z_tip_30", "z_tip_31", "z_tip_32"},
    {"v_tip", "v_tip_2", "v_tip_3", "v_tip_4", "v_tip_5", "v_tip_6", "v_tip_7", "v_tip_8", "v_tip_9", "v_tip_10",
     "v_tip_11", "v_tip_12", "v_tip_13", "v_tip_14", "v_tip_15", "v_tip_16", "v_tip_17", "v_tip_18", "v_tip_19",
     "v_tip_20", "v_tip_21", "v_tip_22", "v_tip_23", "v_tip_24", "v_tip_25", "v_tip_26", "v_tip_27", "v_tip_28",
     "v_tip_29", "v_tip_30", "v_tip_31", "v_tip_32"},
    {"F_harvester", "F_harvester_2", "F_harvester_3", "F_harvester_4", "F_harvester_5", "F_harvester_6",
     "F_harvester_7", "F_harvester_8", "F_harvester_9", "F_harvester_10", "F_harvester_11", "F_harvester_12",
     "F_harvester_13", "F_harvester_14", "F_harvester_15", "F_harvester_16", "F_harvester_17", "F_harvester_18",
     "F_harvester_19", "F_harvester_20", "F_harvester_21", "F_harvester_22", "F_harvester_23", "F_harvester_24",
     "F_harvester_25", "F_harvester_26", "F_harvester_27", "F_harvester_28", "F_harvester_29", "F_harvester_30",
     "F_harvester_31", "F_harvester_32"},
    {"P_electric", "P_electric_2", "P_electric_3", "P_electric_4", "P_electric_5", "P_electric_6", "P_electric_7",
     "P_electric_8", "P_electric_9", "P_electric_10", "P_electric_11", "P_electric_12", "P_electric_13",
     "P_electric_14", "P_electric_15", "P_electric_16", "P_electric_17", "P_electric_18", "P_electric_19",
     "P_electric_20", "P_electric_21", "P_electric_22", "P_electric_23", "P_electric_24", "P_electric_25",
     "P_electric_26", "P_electric_27", "P_electric_28", "P_electric_29", "P_electric_30", "P_electric_31",
     "P_electric_32"},
    {"I_coil", "I_coil_2", "I_coil_3", "I_coil_4", "I_coil_5", "I_coil_6", "I_coil_7", "I_coil_8", "I_coil_9",
     "I_coil_10", "I_coil_11", "I_coil_12", "I_coil_13", "I_coil_14", "I_coil_15", "I_coil_16", "I_coil_17",
     "I_coil_18", "I_coil_19", "I_coil_20", "I_coil_21", "I_coil_22", "I_coil_23", "I_coil_24", "I_coil_25",
     "I_coil_26", "I_coil_27", "I_coil_28", "I_coil_29", "I_coil_30", "I_coil_31", "I_coil_32"},
    {"U_oc", "U_oc_2", "U_oc_3", "U_oc_4", "U_oc_5", "U_oc_6", "U_oc_7", "U_oc_8", "U_oc_9", "U_oc_10", "U_oc_11",
     "U_oc_12", "U_oc_13", "U_oc_14", "U_oc_15", "U_oc_16", "U_oc_17", "U_oc_18", "U_oc_19", "U_oc_20", "U_oc_21",
     "U_oc_22", "U_oc_23", "U_oc_24", "U_oc_25", "U_oc_26", "U_oc_27", "U_oc_28", "U_oc_29", "U_oc_30", "U_oc_31",
     "U_oc_32"},
    {"U_load", "U_load_2", "U_load_3", "U_load_4", "U_load_5", "U_load_6", "U_load_7", "U_load_8", "U_load_9",
     "U_load_10", "U_load_11", "U_load_12", "U_load_13", "U_load_14", "U_load_15", "U_load_16", "U_load_17",
     "U_load_18", "U_load_19", "U_load_20", "U_load_21", "U_load_22", "U_load_23", "U_load_24", "U_load_25",
     "U_load_26", "U_load_27", "U_load_28", "U_load_29", "U_load_30", "U_load_31", "U_load_32"},
    {"M_lever", "M_lever_2", "M_lever_3", "M_lever_4", "M_lever_5", "M_lever_6", "M_lever_7", "M_lever_8",
     "M_lever_9", "M_lever_10", "M_lever_11", "M_lever_12", "M_lever_13", "M_lever_14", "M_lever_15", "M_lever_16",
     "M_lever_17", "M_lever_18", "M_lever_19", "M_lever_20", "M_lever_21", "M_lever_22", "M_lever_23",
     "M_lever_24", "M_lever_25", "M_lever_26", "M_lever_27", "M_lever_28", "M_lever_29", "M_lever_30",
     "M_lever_31", "M_lever_32"},
    {"M_hinge", "M_hinge_2", "M_hinge_3", "M_hinge_4", "M_hinge_5", "M_hinge_6", "M_hinge_7", "M_hinge_8",
     "M_hinge_9", "M_hinge_10", "M_hinge_11", "M_hinge_12", "M_hinge_13", "M_hinge_14", "M_hinge_15", "M_hinge_16",
     "M_hinge_17", "M_hinge_18", "M_hinge_19", "M_hinge_20", "M_hinge_21", "M_hinge_22", "M_hinge_23",
     "M_hinge_24", "M_hinge_25", "M_hinge_26", "M_hinge_27", "M_hinge_28", "M_hinge_29", "M_hinge_30",
     "M_hinge_31", "M_hinge_32"},
    {"V_store", "V_store_2", "V_store_3", "V_store_4", "V_store_5", "V_store_6", "V_store_7", "V_store_8",
     "V_store_9", "V_store_10", "V_store_11", "V_store_12", "V_store_13", "V_store_14", "V_store_15", "V_store_16",
     "V_store_17", "V_store_18", "V_store_19", "V_store_20", "V_store_21", "V_store_22", "V_store_23",
     "V_store_24", "V_store_25", "V_store_26", "V_store_27", "V_store_28", "V_store_29", "V_store_30",
     "V_store_31", "V_store_32"},
};

_Static_assert(EEH_MAX_EEH == 32, "channels.h: one name per harvester of the largest array");

#endif

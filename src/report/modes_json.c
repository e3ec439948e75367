/* modes_json.c: the `eeh modes` report as JSON (layout in report/json.h). */
#include "eeh/report.h"
#include "report/json.h"

json_t *eeh_modes_json(const eeh_modes_report *r, const eeh_report_info *info)
{
    json_t *doc = json_object(), *groups = json_object();
    int bad = !doc || !groups;
    json_t *arr[EEH_MODE_GROUPS] = {0};
    for (int g = 0; g < EEH_MODE_GROUPS && !bad; g++) {
        arr[g] = json_array();
        bad |= !arr[g] || json_object_set_new(groups, eeh_mode_group_name(g), arr[g]) != 0;
    }
    for (size_t i = 0; i < r->n && !bad; i++) {
        const eeh_mode_entry *e = &r->e[i];
        if (e->group < 0 || e->group >= EEH_MODE_GROUPS) continue;
        json_t *o = json_pack("{s:s,s:o,s:s}", "label", e->label, "f", eeh_json_number(e->f), "note", e->note);
        bad |= !o || json_array_append_new(arr[e->group], o) != 0;
    }
    if (!bad) {
        bad |= eeh_json_header(doc, info) != 0;
        bad |= json_object_set_new(doc, "speed", eeh_json_number(r->speed)) != 0;
        bad |= json_object_set_new(doc, "contact_k", eeh_json_number(r->contact_k)) != 0;
        bad |= json_object_set_new(doc, "point_stiffness", eeh_json_number(r->point_stiffness)) != 0;
        bad |= json_object_set_new(doc, "point_stiffness_zimmermann", eeh_json_number(r->point_stiffness_zimmermann)) != 0;
        json_t *lv = json_pack("{s:o,s:o,s:o,s:o,s:o,s:o}", "f1", eeh_json_number(r->lever.f1), "f_n",
                               eeh_json_number(r->lever.fn), "lever_zeta", eeh_json_number(r->lever.zeta),
                               "lever_modal_mass", eeh_json_number(r->lever.modal_mass), "band_lo",
                               eeh_json_number(r->lever_band_lo), "band_hi", eeh_json_number(r->lever_band_hi));
        bad |= json_object_set_new(doc, "lever_damped_mode", lv) != 0;
        bad |= json_object_set(doc, "groups", groups) != 0;
        bad |= json_object_set_new(doc, "units",
                                   json_pack("{s:s,s:s,s:s,s:s,s:s,s:s,s:s}", "f", "Hz", "speed", "m/s", "contact_k", "N/m",
                                             "point_stiffness", "N/m", "point_stiffness_zimmermann", "N/m",
                                             "lever_zeta", "1", "lever_modal_mass", "kg")) != 0;
    }
    json_decref(groups);
    if (bad) {
        json_decref(doc);
        return NULL;
    }
    return doc;
}

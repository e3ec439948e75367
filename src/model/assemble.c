/* assemble.c: builds the second-order system of one run from eeh_params:
 * the run plan (motion, window, rail span, the dt-resolution check), then
 * the model: mesh and numbering (model/mesh.h), the attachments
 * (model/attach.h), the wheels and contact law (model/contact.h), and the
 * assembly (model/assembler.h) of the rail, the support seats
 * (model/support.h), the attachments and the vehicle (model/vehicle.h), in
 * that order (paper Fig. 1-2, track-parameters.md).
 * Track and lever self-weight are left out: in a linear system they only add
 * a constant static offset. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "eeh/modes.h"
#include "eeh/sim.h"
#include "model/assembler.h"
#include "model/channels.h"
#include "model/lever.h"
#include "model/mesh.h"
#include "model/model.h"
#include "model/vehicle.h"

/* The frequencies solver.dt must resolve, and the check (see eeh/sim.h). */
static eeh_status resolution(const eeh_params *p, eeh_run_plan *pl, eeh_error *err)
{
    const double two_pi = 6.283185307179586, N = EEH_STEPS_PER_PERIOD;
    pl->f_contact = pl->f_lever = NAN;
    if (p->vehicle_kind != EEH_VEH_LOADS) {
        double G, kh = eeh_contact_stiffness(p, eeh_vehicle_wheel_load(p), &G);
        pl->f_contact = sqrt(kh / (0.5 * p->wheelset_mass)) / two_pi;
    }
    /* support passing, and the irregularity's shortest wavelength (a csv
     * profile's content is not known here: support passing only) */
    double V = p->speed, fe = V / p->spacing;
    const char *fe_what = "support passing V / track.spacing";
    double lam = 0;
    const char *lam_key = NULL;
    switch (p->irr_kind) {
    case EEH_IRR_HARMONIC:
    case EEH_IRR_DIP:
    case EEH_IRR_BUMP:
        if (p->irr_amplitude > 0) lam = p->irr_wavelength, lam_key = "irregularity.wavelength";
        break;
    case EEH_IRR_GERMAN_LOW:
    case EEH_IRR_GERMAN_HIGH:
    case EEH_IRR_CHINESE:
    case EEH_IRR_FRA6:
        if (p->irr_scale > 0) lam = p->irr_lambda_min, lam_key = "irregularity.lambda_min";
        break;
    default:
        break;
    }
    if (lam_key && V / lam > fe) fe = V / lam, fe_what = lam_key;
    pl->f_excite = fe;
    double fmax = fe;
    const char *what = fe_what;
    if (pl->f_contact > fmax) fmax = pl->f_contact, what = "the wheelset on its contact spring";
    const eeh_attach_ops *kind = eeh_attach_kind(p);
    if (kind && kind->modes) { /* the EEH's own first mode (the lever's) */
        double f1[1] = {NAN};
        eeh_status st = kind->modes->freqs(p, f1, 1, err);
        if (st != EEH_OK) return st;
        pl->f_lever = f1[0];
        double fo = fmax > 0 ? fmax : 0;
        pl->lever_stiff = !(pl->f_lever < EEH_LEVER_STIFF * fo) && fo > 0;
        if (!pl->lever_stiff && pl->f_lever > fmax) fmax = pl->f_lever, what = "the lever's first mode";
    }
    pl->dt_max = fmax > 0 ? 1.0 / (N * fmax) : INFINITY;
    if (p->dt > pl->dt_max * (1 + 1e-12)) {
        char where[96] = "";
        if (what == fe_what && lam_key) snprintf(where, sizeof where, " at %s = %g m", lam_key, lam);
        return eeh_fail(err, EEH_E_INPUT,
                        "key 'solver.dt' = %g s: does not resolve %s%s (%.4g Hz: %.3g steps per period, at least "
                        "%g needed); allowed <= %.4g s",
                        p->dt, what, where, fmax, 1.0 / (fmax * p->dt), N, pl->dt_max);
    }
    return EEH_OK;
}

int eeh_step_count(double t_end, double dt, size_t *n)
{
    double k = ceil(t_end / dt - 1e-9);
    if (!(k >= 0 && k <= EEH_MAX_STEPS)) return -1;
    *n = (size_t)k;
    return 0;
}

/* One run's time plan: motion, window, rail span and step count, with the
 * limits of eeh/sim.h (EEH_MAX_STEPS, the solver.duration maximum). Derived
 * times are checked before any conversion to a count: a tiny speed gives an
 * enormous (or infinite) travel time, whose step count does not fit a
 * size_t. */
static eeh_status run_length(const eeh_params *p, eeh_run_plan *pl, eeh_error *err)
{
    memset(pl, 0, sizeof *pl);
    if (p->run_kind != EEH_RUN_TRACK) return EEH_OK;
    double d_last = eeh_vehicle_span(p);
    double wm = p->window_margin;
    double xo[EEH_MAX_EEH], phis[EEH_MAX_EEH];
    int ne = eeh_mesh_eeh_fractions(p, phis, xo);
    double span = xo[ne - 1]; /* an array: the window covers the passage over all of it */
    pl->x_front0 = p->obs_offset - wm - p->run_in;
    pl->travel = p->run_in + 2 * wm + d_last + span;
    const eeh_param_info *dur = eeh_param_find("solver.duration");
    const double t_max = dur ? dur->hi : 1000.0;
    const int derived = p->speed > 0 && !(p->duration > 0);
    if (p->speed > 0) {
        pl->t_end = derived ? pl->travel / p->speed : p->duration;
        pl->t_win0 = p->run_in / p->speed;
        pl->t_win1 = pl->travel / p->speed;
        if (pl->t_win1 > pl->t_end) pl->t_win1 = pl->t_end;
        if (pl->t_win0 > pl->t_end) pl->t_win0 = 0;
    } else {
        if (!(p->duration > 0))
            return eeh_fail(err, EEH_E_INPUT, "key 'solver.duration': must be > 0 s when vehicle.speed = 0");
        pl->t_end = p->duration;
        pl->t_win0 = 0;
        pl->t_win1 = pl->t_end;
        pl->x_front0 = p->obs_offset; /* standing on the observation point */
    }
    /* the fastest speed that fits both limits, for the message */
    double t_ok = fmin(t_max, EEH_MAX_STEPS * p->dt);
    if (derived && !(pl->t_end <= t_max))
        return eeh_fail(err, EEH_E_INPUT,
                        "key 'vehicle.speed' = %g m/s: the run would simulate %.3g s (travel %g m / speed), more than "
                        "the %g s allowed (the solver.duration limit); allowed >= %.3g m/s here, or set "
                        "solver.duration",
                        p->speed, pl->t_end, pl->travel, t_max, pl->travel / t_ok);
    pl->steps = ceil(pl->t_end / p->dt - 1e-9);
    size_t n_steps;
    if (eeh_step_count(pl->t_end, p->dt, &n_steps) != 0) {
        if (derived)
            return eeh_fail(err, EEH_E_INPUT,
                            "key 'vehicle.speed' = %g m/s: the run would take %.3g steps (%.3g s simulated, "
                            "solver.dt = %g s), more than the %g allowed; allowed >= %.3g m/s here, or raise "
                            "solver.dt",
                            p->speed, pl->steps, pl->t_end, p->dt, EEH_MAX_STEPS, pl->travel / t_ok);
        return eeh_fail(err, EEH_E_INPUT,
                        "key 'solver.dt' = %g s: the run would take %.3g steps (solver.duration = %g s), more than "
                        "the %g allowed; allowed >= %.3g s here",
                        p->dt, pl->steps, pl->t_end, EEH_MAX_STEPS, pl->t_end / EEH_MAX_STEPS);
    }
    /* the rail spans every wheel position of the run AND the observation
     * point and every harvester of an array (a solver.duration shorter than
     * the travel must not leave them off the mesh), with end_margin beyond
     * both */
    double x_front_end = pl->x_front0 + p->speed * pl->t_end;
    pl->rail_x0 = fmin(pl->x_front0 - d_last, p->obs_offset) - p->end_margin;
    pl->rail_x1 = fmax(fmax(x_front_end, pl->x_front0), p->obs_offset + span) + p->end_margin;
    double kmin = floor(pl->rail_x0 / p->spacing), kmax = ceil(pl->rail_x1 / p->spacing), fr[EEH_MESH_FR_MAX];
    double bays = fmax(kmax - kmin, 2), nf = eeh_mesh_bay_fractions(p->elements_per_bay, phis, ne, fr);
    pl->dofs = 2 * (bays * nf + 1) + (bays + 1) * (p->layers - 1) + (double)eeh_attach_ndof(p) * ne +
               (double)eeh_vehicle_ndof(p);
    int full_runs;
    pl->runs = eeh_attach_runs(p, &full_runs);
    pl->seconds = pl->steps * pl->dofs * full_runs * EEH_SECONDS_PER_DOF_STEP;
    /* the recorded trace (issue 20, item 14: 16 cars, 32 harvesters at 1 m/s
     * wanted ~19 GB and grew until the machine ran out): the channels of
     * eeh_recorder_init (src/observe/record.c), counted from above: t,
     * x_front, the rail's z, v, a; force and irregularity per wheel; body;
     * pad; slab z, v, a; the harvester's 8 (with a mount), and M_hinge
     * and V_store where the fatigue and bridge models record them; per further
     * place of an array its rail and slab channels, and the harvester's
     * (EEH_CH_COUNT less the two optional ones) with a mount (test_run_length checks the bound
     * against the recorder's list) */
    const int harv = eeh_attach_kind(p) != NULL;
    const int opt = (eeh_lever_has_stress(p) && p->lever_material != EEH_MAT_NONE) + eeh_lever_has_bridge(p);
    pl->channels = 5 + 2.0 * eeh_vehicle_wheels(p) + 1 + 1 + 3 + (harv ? 8 + opt : 0) +
                   (double)(ne - 1) * (harv ? EEH_CH_COUNT - 2 + opt : 6);
    double cap = 4096;
    while (cap < pl->steps + 1) cap *= 2;
    pl->trace_bytes = pl->channels * cap * sizeof(double);
    if (pl->trace_bytes > p->max_memory)
        return eeh_fail(err, EEH_E_INPUT,
                        "key 'solver.max_memory' = %.3g B: the run's recorded trace needs %.3g B (%.0f channels x %.3g "
                        "samples x 8 B, in doubling blocks); allowed >= %.3g B here, or shorten the run (vehicle.speed, "
                        "solver.duration, solver.dt) or record fewer channels (vehicle.cars, eeh.count)",
                        p->max_memory, pl->trace_bytes, pl->channels, cap, pl->trace_bytes);
    return EEH_OK;
}

eeh_status eeh_run_plan_get(const eeh_params *p, eeh_run_plan *pl, eeh_error *err)
{
    eeh_status st = run_length(p, pl, err);
    if (st != EEH_OK || p->run_kind != EEH_RUN_TRACK) return st;
    if ((st = resolution(p, pl, err)) != EEH_OK) return st;
    /* the irregularity over the meshed rail (rounded out to supports as
     * eeh_mesh_build does), so that a component count too small for the
     * track fails here, before a long run announces itself */
    double s = p->spacing, kmin = floor(pl->rail_x0 / s), kmax = ceil(pl->rail_x1 / s);
    if (kmax - kmin < 2) kmax = kmin + 2;
    pl->irr_s0 = kmin * s - p->obs_offset;
    pl->irr_s1 = kmax * s - p->obs_offset;
    if ((st = eeh_irreg_check(p, pl->irr_s0, pl->irr_s1, err)) != EEH_OK) return st;
    size_t nc = 0;
    if (eeh_irreg_kind_is_random(p->irr_kind) &&
        (st = eeh_irreg_components(p, pl->irr_s1 - pl->irr_s0, &nc, err)) != EEH_OK)
        return st;
    pl->irr_components = (int)nc;
    return EEH_OK;
}

/* The whole system, in both assembly passes: rail, seats, attachments,
 * vehicle (this order is the order of the additions into M, C, K). */
static void stamp_model(const void *ctx, eeh_asm *a)
{
    const eeh_model *m = ctx;
    const eeh_params *p = &m->p;
    for (size_t i = 0; i + 1 < m->n_nodes; i++) {
        size_t d[4] = {m->node_dof[i], m->node_dof[i] + 1, m->node_dof[i + 1], m->node_dof[i + 1] + 1};
        eeh_asm_beam(a, d, m->node_x[i + 1] - m->node_x[i], p->rail_EI, p->rail_mass, 0.0);
    }
    for (size_t k = 0; k < m->n_seats; k++) eeh_support_stamp(&m->support, &m->seat[k], a);
    for (size_t i = 0; i < m->n_att; i++) m->att[i].ops->stamp(&m->att[i], m, a);
    if (m->vstart < m->n) eeh_vehicle_stamp(p, m->vstart, m->P0, a);
}

static eeh_status build(eeh_model *m, const eeh_attachment *extra, size_t n_extra, eeh_error *err)
{
    const eeh_params *p = &m->p;

    /* motion and window */
    eeh_run_plan pl;
    eeh_status st = run_length(p, &pl, err); /* resolution: eeh_run, eeh_evaluate */
    if (st != EEH_OK) return st;
    m->obs_x = p->obs_offset;
    m->speed = p->speed;
    m->x_front0 = pl.x_front0;
    m->t_end = pl.t_end;
    m->t_win0 = pl.t_win0;
    m->t_win1 = pl.t_win1;

    /* mesh, supports, attachments, numbering */
    eeh_support_get(p, &m->support);
    if ((st = eeh_attach_list(p, &m->att, &m->n_att, err)) != EEH_OK) return st;
    if (n_extra) {
        eeh_attachment *all = realloc(m->att, (m->n_att + n_extra) * sizeof *all);
        if (!all) return eeh_fail(err, EEH_E_NOMEM, "out of memory");
        m->att = all;
        for (size_t i = 0; i < n_extra; i++) m->att[m->n_att++] = (eeh_attachment){.ops = extra[i].ops, .x = extra[i].x};
    }
    if ((st = eeh_mesh_build(m, pl.rail_x0, pl.rail_x1, pl.travel, err)) != EEH_OK) return st;
    if ((st = eeh_mesh_number(m, &m->vstart, err)) != EEH_OK) return st;
    m->n = m->vstart + eeh_vehicle_ndof(p);
    m->body_dof = eeh_vehicle_body_dof(p, m->vstart);

    /* wheels and the contact law */
    int nw = eeh_vehicle_wheels(p);
    double *off = malloc((size_t)nw * sizeof *off);
    if (off) eeh_vehicle_offsets(p, off);
    int rc = off ? eeh_contact_init(m, off, nw, eeh_vehicle_ndof(p) ? m->vstart : EEH_NONE, eeh_vehicle_wheel_load(p))
                 : -1;
    free(off);
    if (rc != 0) return eeh_fail(err, EEH_E_NOMEM, "out of memory");

    for (size_t i = 0; i < m->n_att; i++)
        if ((st = m->att[i].ops->place(&m->att[i], m, err)) != EEH_OK) return st;
    return eeh_assemble(m->n, stamp_model, m, &m->prof, &m->M, &m->C, &m->K, &m->f0, err);
}

eeh_status eeh_model_create(const eeh_params *p, eeh_model **out, eeh_error *err)
{
    return eeh_model_create_with(p, NULL, 0, out, err);
}

eeh_status eeh_model_create_with(const eeh_params *p, const eeh_attachment *extra, size_t n_extra, eeh_model **out,
                                 eeh_error *err)
{
    *out = NULL;
    eeh_status st = eeh_params_check(p, err);
    if (st != EEH_OK) return st;
    eeh_model *m = calloc(1, sizeof *m);
    if (!m) return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    m->p = *p;
    m->obs_seat = m->body_dof = EEH_NONE;
    st = build(m, extra, n_extra, err);
    if (st == EEH_OK) {
        double smin = m->node_x[0] - m->obs_x, smax = m->node_x[m->n_nodes - 1] - m->obs_x;
        st = eeh_irreg_create(p, smin, smax, &m->irr, err);
    }
    if (st != EEH_OK) {
        eeh_model_destroy(m);
        return st;
    }
    *out = m;
    return EEH_OK;
}

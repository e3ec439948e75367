/* cmd_modes.c: `eeh modes` — the frequencies a designer tunes against:
 * the vehicle's (rigid track), the track's characteristic ones, the
 * excitation frequencies at the problem's speed and the lever's (library:
 * eeh_modes in eeh/modes.h). */
#include <math.h>
#include <string.h>

#include "cli/cli.h"
#include "eeh/modes.h"
#include "eeh/report.h"
#include "report/json.h"

const char eeh_usage_modes[] =
    "usage: eeh modes [PROBLEM] [--set SECTION.KEY=VALUE]... [--json FILE|-]\n"
    "                 [--quiet]\n\n"
    "Natural and excitation frequencies of the problem (frequencies only, no\n"
    "mode shapes), as a table of group, label and frequency in Hz:\n"
    "  vehicle     the vehicle on rigid track (wheels on their contact springs):\n"
    "              eigenvalues of the model's M, K, labelled by the dominant DOF\n"
    "  track       rail seat chain (rail on pad, slab share on its layer),\n"
    "              pinned-pinned, P2-type wheelset on the track point stiffness\n"
    "              (closed forms; the point stiffness from a static solve)\n"
    "  excitation  axle, bogie, car and support passing at vehicle.speed, and the\n"
    "              irregularity's wavelength band\n"
    "  lever       first 3 lever frequencies (eeh.mount = lever; near end held by\n"
    "              the rail, far end free) and the first damped mode with the\n"
    "              harvester: its f_n, lever_zeta, lever_modal_mass (kg, at the\n"
    "              far end) and half-power band f_n (1 -+ zeta); band_share, the\n"
    "              reference's variance in that band, is in the run's summary\n"
    "and the track's static point stiffness at the observation point (with\n"
    "Zimmermann's continuous-support value for comparison).\n\n"
    "  PROBLEM      problem file (default: the built-in default problem)\n"
    "  --set K=V    override a parameter (repeatable, applied in order)\n"
    "  --json F     write the result as JSON to F ('-' = print it on stdout\n"
    "               instead of the table)\n"
    "  --quiet, -q  no table (with --json FILE: write only the file)\n";

static void print_table(const eeh_problem *pb, const eeh_modes_report *r)
{
    printf("problem %s (%s), speed %.6g m/s\n", pb->name, pb->path[0] ? pb->path : "built-in", r->speed);
    printf("%-11s %-40s %12s\n", "group", "label", "f [Hz]");
    for (size_t i = 0; i < r->n; i++) {
        const eeh_mode_entry *e = &r->e[i];
        if (isfinite(e->f)) printf("%-11s %-40s %12.5g\n", eeh_mode_group_name(e->group), e->label, e->f);
        else printf("%-11s %-40s %12s\n", eeh_mode_group_name(e->group), e->label, "-");
    }
    if (isfinite(r->lever.zeta))
        printf("first damped lever mode (harvester on, rail and slab held): f_n %.5g Hz, lever_zeta %.4g, "
               "lever_modal_mass %.4g kg at the far end; half-power band %.5g .. %.5g Hz\n",
               r->lever.fn, r->lever.zeta, r->lever.modal_mass, r->lever_band_lo, r->lever_band_hi);
    if (isfinite(r->point_stiffness))
        printf("track point stiffness at the observation point %.5g N/m (Zimmermann, continuous: %.5g N/m)\n",
               r->point_stiffness, r->point_stiffness_zimmermann);
}

typedef struct {
    eeh_cli_problem po;
    const char *json;
    int quiet;
} modes_opts;
enum { M_JSON, M_QUIET, M_SET, M_N };
static const eeh_cli_opt modes_options[M_N] = {
    [M_JSON] = {"json", 0, 1}, [M_QUIET] = {"quiet", 'q', 0}, [M_SET] = {"set", 0, 1}};
static int modes_opt(void *user, int k, const char *v)
{
    modes_opts *o = user;
    if (k == M_JSON) o->json = v;
    else if (k == M_QUIET) o->quiet = 1;
    else return eeh_cli_problem_set(&o->po, v);
    return 0;
}
static int modes_operand(void *user, const char *arg) { return eeh_cli_problem_file(&((modes_opts *)user)->po, "modes", arg); }

int eeh_cmd_modes(int argc, char **argv)
{
    modes_opts mo = {0};
    int r = eeh_cli_parse(argc, argv, modes_options, M_N, modes_opt, modes_operand, &mo);
    if (r) {
        eeh_cli_problem_free(&mo.po);
        return r > 0 ? EEH_EXIT_OK : EEH_EXIT_INPUT;
    }
    eeh_cli_problem po = mo.po;
    const char *json = mo.json;
    int quiet = mo.quiet;
    if (json && !json[0]) {
        eeh_cli_problem_free(&po);
        return eeh_cli_usage_error("modes", "empty file name");
    }
    eeh_problem pb;
    eeh_error err = {0};
    eeh_status st = eeh_cli_problem_load(&po, &pb, &err);
    eeh_cli_problem_free(&po);
    eeh_modes_report rep;
    if (st == EEH_OK && (st = eeh_modes(&pb.params, &rep, &err)) != EEH_OK) eeh_problem_locate(&pb, &err);
    json_t *doc = NULL;
    if (st == EEH_OK && json) {
        eeh_report_info info = {pb.name, pb.path, NULL};
        doc = eeh_modes_json(&rep, &info);
        if (!doc) st = eeh_fail(&err, EEH_E_NOMEM, "out of memory building the modes report");
    }
    int to_stdout = json && strcmp(json, "-") == 0;
    if (st == EEH_OK && json && !to_stdout) {
        eeh_commit g;
        FILE *fp;
        eeh_commit_begin(&g);
        fp = NULL;
        if ((st = eeh_commit_open(&g, json, &fp, &err)) == EEH_OK && (st = eeh_json_write(fp, doc, &err)) == EEH_OK)
            st = eeh_commit_finish(&g, &err);
        else
            eeh_commit_blame(&g, fp, &err), eeh_commit_abort(&g);
    }
    int code = EEH_EXIT_OK;
    if (st != EEH_OK) code = eeh_cli_error(&err);
    else if (to_stdout) {
        if (eeh_cli_stdout_json(doc, &err)) code = eeh_cli_error(&err);
    } else if (!quiet) {
        print_table(&pb, &rep);
        if (json) printf("wrote %s\n", json);
    }
    json_decref(doc);
    eeh_problem_destroy(&pb);
    return code;
}

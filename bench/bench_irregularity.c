/* bench_irregularity.c: cost of eeh_irreg_create, eeh_irreg_at and the
 * `eeh irregularity` sample + PSD, at the defaults (german_low, band 1-80 m,
 * 1024 components) on a 70 m track. Prints one line per figure. */
#include <math.h>
#include <stdio.h>

#include "eeh/irregularity.h"
#include "timing.h"

static void bench_create(const eeh_params *p, double s_min, double s_max, const char *what)
{
    eeh_irreg *ir = NULL;
    eeh_error err = {0};
    int reps = 0;
    double t0 = bt_now(), t;
    do {
        if (eeh_irreg_create(p, s_min, s_max, &ir, &err) != EEH_OK) {
            printf("create %-44s refused: %s\n", what, err.msg);
            return;
        }
        eeh_irreg_destroy(ir);
        reps++;
    } while ((t = bt_now() - t0) < 0.5);
    printf("create %-44s %9.3f ms\n", what, 1e3 * t / reps);
}

int main(void)
{
    eeh_params p;
    eeh_params_default(&p);
    p.irr_kind = EEH_IRR_GERMAN_LOW;
    bench_create(&p, -60.0, 10.0, "(default: 1024 comp., 70 m)");
    bench_create(&p, -300.0, 0.0, "(1024 comp., 300 m)");
    p.irr_components = 4096;
    bench_create(&p, -300.0, 0.0, "(4096 comp., 300 m)");
    p.irr_components = 1024;

    eeh_irreg *ir = NULL;
    if (eeh_irreg_create(&p, -60.0, 10.0, &ir, NULL) != EEH_OK) return 1;
    const int n = 20000000;
    double sum = 0.0, t0 = bt_now();
    for (int i = 0; i < n; i++) sum += eeh_irreg_at(ir, -60.0 + 70.0 * (double)((i * 7919LL) % n) / n);
    double t = bt_now() - t0;
    printf("eeh_irreg_at (random kind, table)                  %9.2f ns/call   (checksum %.3g)\n", 1e9 * t / n, sum);
    t0 = bt_now();
    for (int i = 0; i < n; i++) sum += eeh_irreg_slope(ir, -60.0 + 70.0 * (double)((i * 7919LL) % n) / n);
    t = bt_now() - t0;
    printf("eeh_irreg_slope                                    %9.2f ns/call\n", 1e9 * t / n);
    const int m = 20000;
    t0 = bt_now();
    for (int i = 0; i < m; i++) sum += eeh_irreg_at(ir, 20.0 + i * 1e-3); /* outside: direct sum */
    t = bt_now() - t0;
    printf("eeh_irreg_at outside the table (direct sum)        %9.2f us/call\n", 1e6 * t / m);
    eeh_irreg_destroy(ir);

    eeh_irreg_psd_table tab;
    t0 = bt_now();
    eeh_error err = {0};
    if (eeh_irreg_sample_psd(&p, 20000.0, 3, &tab, &err) != EEH_OK) {
        fprintf(stderr, "%s\n", err.msg);
        return 1;
    }
    t = bt_now() - t0;
    printf("eeh_irreg_sample_psd 20 km (80001 samples, %zu seg) %8.1f ms\n", tab.segments, 1e3 * t);
    eeh_irreg_psd_table_destroy(&tab);
    return sum == 12345.0;
}

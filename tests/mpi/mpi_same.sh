#!/usr/bin/env bash
# tests/mpi/mpi_same.sh EEH MPIEXEC TMP (registered only in -DEEH_MPI=ON builds):
# a scan, an optimize, a Pareto front and a calibration under `mpirun -np 3
# --oversubscribe` give the journals and the optimum of the threaded run bit
# for bit (docs/cluster.md). The optimize has three starts (batches over the
# ranks), the one-way fast path, the report's slices and a two-way
# confirmation (journal-confirm.tsv); the calibration's designs are target
# jobs (one with an inner argmin search) of the analytic model.
set -euo pipefail
eeh=$1 MPIEXEC=$2 tmp=$3
here=$(cd "$(dirname "$0")" && pwd)
. "$here/common.sh"
rm -rf "$tmp" && mkdir -p "$tmp" && cd "$tmp"

# 9 two-way designs (lever ratio x load damping)
cat > scan.ini <<'INI'
[lever]
EI = 1000
[variable lever.ratio]
lower = 2
upper = 10
[variable harvester.Cl]
lower = 20
upper = 200
[objective]
maximize = paf
[scan]
method = grid
points = 3
INI
"$eeh" scan scan.ini --out thr -j 2 -q
mpi 3 "$eeh" scan scan.ini --out mpi -q
same_journal thr/journal-scan.tsv mpi/journal-scan.tsv
same_report thr/scan.json mpi/scan.json best
# the companion runs are computed once for all ranks (backend_mpi.c,
# share_companions), as for the threads' one store: 1 no-EEH run + a PAF
# reference per harvester.Cl = 4 (each rank would compute its own: up to 12)
runs() { python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["evaluations"]["companion_runs"])' "$1"; }
[ "$(runs thr/scan.json)" = 4 ] && [ "$(runs mpi/scan.json)" = 4 ] ||
  { echo "FAIL: companion runs: $(runs thr/scan.json) with threads, $(runs mpi/scan.json) under MPI (expected 4 and 4)"; exit 1; }
echo "scan: $(($(wc -l < mpi/journal-scan.tsv) - 2)) records, same under mpirun -np 3 as with 2 threads; 4 companion runs on both"

cat > opt.ini <<'INI'
[eeh]
coupling = one_way
[lever]
EI = 1000
[variable lever.ratio]
lower = 2
upper = 10
[variable harvester.Cl]
lower = 20
upper = 200
scale = log
[objective]
maximize = paf
[study]
algorithm = GN_DIRECT_L
local = LN_BOBYQA
starts = 3
maxeval = 10
local_maxeval = 8
seed = 5
slice_points = 5
confirm = two_way
confirm_maxeval = 5
INI
"$eeh" optimize opt.ini --out thr -j 2 -q
mpi 3 "$eeh" optimize opt.ini --out mpi -q
same_journal thr/journal-optimize.tsv mpi/journal-optimize.tsv
same_journal thr/journal-confirm.tsv mpi/journal-confirm.tsv
same_report thr/report.json mpi/report.json optimum
same_report thr/report.json mpi/report.json confirmation
same_report thr/report.json mpi/report.json starts_detail
# the one-way drive (the no-EEH run and its trace) goes from rank 0 to the workers, and the
# confirmation's runs are shared: 4 companion runs, as with threads (each rank its own drive: 6)
[ "$(runs thr/report.json)" = "$(runs mpi/report.json)" ] ||
  { echo "FAIL: optimize companion runs: $(runs thr/report.json) with threads, $(runs mpi/report.json) under MPI"; exit 1; }
echo "optimize: $(($(wc -l < mpi/journal-optimize.tsv) - 2)) + $(($(wc -l < mpi/journal-confirm.tsv) - 2)) records, same under mpirun -np 3"

# Pareto front: epsilon levels over the ranks (one-way, small budget)
cat > pareto.ini <<'INI'
[eeh]
coupling = one_way
[lever]
ratio = 10
[variable harvester.Cl]
lower = 10
upper = 3000
scale = log
[objective]
maximize = power_mean
[pareto]
objective2 = stroke
sense = minimize
points = 4
[study]
algorithm = GN_ORIG_DIRECT_L
local = LN_COBYLA
maxeval = 8
local_maxeval = 6
seed = 3
INI
"$eeh" pareto pareto.ini --out thr -j 2 -q
mpi 3 "$eeh" pareto pareto.ini --out mpi -q
same_journal thr/journal-pareto.tsv mpi/journal-pareto.tsv
same_report thr/pareto.json mpi/pareto.json front
echo "pareto: $(($(wc -l < mpi/journal-pareto.tsv) - 2)) records, same under mpirun -np 3"

# calibration: (x - s)^2 at s = 1, and its argmin over s
cat > cal.ini <<'INI'
[run]
kind = analytic
[variable analytic.x]
lower = -3
upper = 3
[target at_s1]
set = analytic.s=1
figure = analytic_q
value = 0.25
[target where]
argmin = analytic.s
lower = -2
upper = 2
figure = analytic_q
value = 0.5
[study]
algorithm = GN_DIRECT_L
maxeval = 20
local_maxeval = 10
INI
"$eeh" calibrate cal.ini --out thr > /dev/null
mpi 3 "$eeh" calibrate cal.ini --out mpi > /dev/null
cmp thr/journal-calibrate.tsv mpi/journal-calibrate.tsv || { echo "FAIL: calibration journals differ"; exit 1; }
same_report thr/calibration.json mpi/calibration.json parameters
same_report thr/calibration.json mpi/calibration.json targets
echo "calibrate: $(($(wc -l < mpi/journal-calibrate.tsv) - 2)) records, the same file under mpirun -np 3"

# a calibration with a discrete variable (analytic.y values = -1 0 1, issue
# 19 item 2): one fit per value, each value's journal the same file under
# mpirun (the jobs carry the value; every rank's runner sets it)
cat > cald.ini <<'INI'
[run]
kind = analytic
[variable analytic.x]
lower = -3
upper = 3
[variable analytic.y]
values = -1 0 1
[target f]
figure = analytic_f
value = 3
[target q]
figure = analytic_q
value = 0.25
[study]
algorithm = GN_DIRECT_L
maxeval = 12
local_maxeval = 8
INI
rm -rf thr mpi
"$eeh" calibrate cald.ini --out thr > /dev/null
mpi 3 "$eeh" calibrate cald.ini --out mpi > /dev/null
for v in -1 0 1; do
  cmp "thr/analytic.y=$v/journal-calibrate.tsv" "mpi/analytic.y=$v/journal-calibrate.tsv" ||
    { echo "FAIL: discrete calibration journals differ (analytic.y=$v)"; exit 1; }
done
same_report thr/calibration.json mpi/calibration.json parameters
same_report thr/calibration.json mpi/calibration.json choices
echo "calibrate (discrete): 3 choices, the same journals under mpirun -np 3"

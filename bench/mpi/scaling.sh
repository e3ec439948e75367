#!/usr/bin/env bash
# bench/mpi/scaling.sh [BUILD] [RUNS]: the scaling figure of docs/cluster.md.
# A two-way scan of 32 designs (lever.ratio 1..12 at EI = 1000 N m^2, the rest the
# defaults) under `mpirun -np 1` and `mpirun -np 2` of BUILD/eeh (a -DEEH_MPI=ON
# build, default build-mpi), and with 1 and 2 threads of the same binary without
# mpirun, interleaved RUNS times (default 3); medians of the wall times (of
# the process, and of the study itself from scan.json: without mpirun's ~1 s
# start-up), the ratios 1 rank / 2 ranks and 1 thread / 2 threads, and the load
# average before and after (the machine is shared: compare the ratios, not the
# seconds). The machine's own ceiling, in the same loop: two independent
# 1-thread scans run at once against one alone (2 x alone / pair: what two
# processes get out of the two cores now; 2.0 on an idle machine).
set -euo pipefail
build=${1:-build-mpi}
runs=${2:-3}
eeh=$(cd "$build" && pwd)/eeh
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
extra=()
if mpirun --version 2>&1 | grep -Eq "Open MPI|OpenRTE"; then extra=(--oversubscribe); fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cat > "$tmp/scan32.ini" <<'INI'
[lever]
EI = 1000
[variable lever.ratio]
lower = 1
upper = 12
[objective]
maximize = paf
[scan]
method = grid
points = 32
INI
wall() { # wall OUTDIR COMMAND...: seconds
  local out=$1; shift
  local t0=$EPOCHREALTIME
  "$@" scan "$tmp/scan32.ini" --out "$out" -q -j 1
  calc "$EPOCHREALTIME - $t0"
}
calc() { awk "BEGIN { print $1 }"; }
median() { sort -g | awk '{a[NR] = $1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }
load0=$(cut -d' ' -f1-3 /proc/loadavg)
: > "$tmp/np1"; : > "$tmp/np2"; : > "$tmp/j1"; : > "$tmp/j2"; : > "$tmp/pair"
for r in $(seq 1 "$runs"); do
  wall "$tmp/o1-$r" mpirun -np 1 "${extra[@]}" "$eeh" >> "$tmp/np1"
  wall "$tmp/o2-$r" mpirun -np 2 "${extra[@]}" "$eeh" >> "$tmp/np2"
  wall "$tmp/t1-$r" "$eeh" >> "$tmp/j1"
  t0=$EPOCHREALTIME; "$eeh" scan "$tmp/scan32.ini" --out "$tmp/t2-$r" -q -j 2
  calc "$EPOCHREALTIME - $t0" >> "$tmp/j2"
  t0=$EPOCHREALTIME # two independent scans at once (the ceiling)
  "$eeh" scan "$tmp/scan32.ini" --out "$tmp/pa-$r" -q -j 1 & pa=$!
  "$eeh" scan "$tmp/scan32.ini" --out "$tmp/pb-$r" -q -j 1
  wait $pa
  calc "$EPOCHREALTIME - $t0" >> "$tmp/pair"
done
load1=$(cut -d' ' -f1-3 /proc/loadavg)
n1=$(median < "$tmp/np1"); n2=$(median < "$tmp/np2"); j1=$(median < "$tmp/j1"); j2=$(median < "$tmp/j2")
pair=$(median < "$tmp/pair")
# the study's own wall time (scan.json), without the launcher's start-up (~1 s for mpirun)
study() { for r in $(seq 1 "$runs"); do python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["wall_time"])' "$tmp/$1-$r/scan.json"; done | median; }
s1=$(study o1); s2=$(study o2); sj1=$(study t1); sj2=$(study t2)
printf 'two-way scan, 32 designs, %d runs each (medians), %s cores, load average %s before, %s after\n' \
  "$runs" "$(nproc)" "$load0" "$load1"
printf '  mpirun -np 1: %6.2f s   mpirun -np 2: %6.2f s   ratio %.2fx\n' "$n1" "$n2" "$(calc "$n1 / $n2")"
printf '  -j 1:         %6.2f s   -j 2:         %6.2f s   ratio %.2fx (the thread pool, same binary)\n' \
  "$j1" "$j2" "$(calc "$j1 / $j2")"
printf '  the study alone (scan.json wall_time): np 1 %.2f s, np 2 %.2f s: %.2fx; -j 1 %.2f s, -j 2 %.2f s: %.2fx\n' \
  "$s1" "$s2" "$(calc "$s1 / $s2")" "$sj1" "$sj2" "$(calc "$sj1 / $sj2")"
# the pair's study time: the later of its two scans to end
sp=$(for r in $(seq 1 "$runs"); do python3 -c 'import json, sys; print(max(json.load(open(p))["wall_time"] for p in sys.argv[1:]))' \
  "$tmp/pa-$r/scan.json" "$tmp/pb-$r/scan.json"; done | median)
ceil=$(calc "2 * $sj1 / $sp")
printf '  ceiling (study times): two 1-thread scans at once %.2f s vs one alone %.2f s: %.2fx; np 2 reaches %.0f %% of it\n' \
  "$sp" "$sj1" "$ceil" "$(calc "100 * ($s1 / $s2) / $ceil")"
# per round: the ratio of the two runs made one after the other (the host's
# speed drifts over seconds; a round's two runs share it), median over rounds
rounds() { for r in $(seq 1 "$runs"); do python3 -c 'import json, sys; a, b = (json.load(open(p))["wall_time"] for p in sys.argv[1:]); print(a / b)' "$tmp/$1-$r/scan.json" "$tmp/$2-$r/scan.json"; done | median; }
rp=$(for r in $(seq 1 "$runs"); do python3 -c 'import json, sys; a, b, c = (json.load(open(p))["wall_time"] for p in sys.argv[1:]); print(2 * a / max(b, c))' \
  "$tmp/t1-$r/scan.json" "$tmp/pa-$r/scan.json" "$tmp/pb-$r/scan.json"; done | median)
printf '  per round (median of the %d rounds'"'"' ratios, study times): np 1 / np 2 %.2fx; -j 1 / -j 2 %.2fx; ceiling %.2fx\n' \
  "$runs" "$(rounds o1 o2)" "$(rounds t1 t2)" "$rp"
printf '  all runs (s): np1 %s | np2 %s | j1 %s | j2 %s | pair %s\n' "$(tr '\n' ' ' < "$tmp/np1")" "$(tr '\n' ' ' < "$tmp/np2")" \
  "$(tr '\n' ' ' < "$tmp/j1")" "$(tr '\n' ' ' < "$tmp/j2")" "$(tr '\n' ' ' < "$tmp/pair")"
# the same results whatever ran them (wall_time column and checksum aside)
strip() { awk -F'\t' 'NR == 2 { for (i = 1; i <= NF; i++) if ($i == "wall_time") w = i } NR >= 2 { o = ""; for (i = 1; i < NF; i++) if (i != w) o = o "\t" $i; print o }' "$1"; }
for d in o2-1 t1-1 t2-1; do
  cmp -s <(strip "$tmp/o1-1/journal-scan.tsv") <(strip "$tmp/$d/journal-scan.tsv") || echo "  WARNING: journal of $d differs from np1's"
done

#!/bin/bash
# bench/bench_oneway_cli.sh: whole commands with the one-way fast path
# (--set eeh.oneway_method=auto) against time stepping (the default,
# --set eeh.oneway_method=time), in interleaved rounds (auto first in even
# rounds, time first in odd ones): median wall times and the median of the
# per-round ratios auto / time. The machine is shared: quote the load.
#   bench/bench_oneway_cli.sh BUILD ROUNDS CMD [ARGS...]
# e.g.  bench/bench_oneway_cli.sh build 5 optimize
#       bench/bench_oneway_cli.sh build 3 scan bench/scan3d_oneway.ini -j 2
#       bench/bench_oneway_cli.sh build 1 calibrate problems/paper_calibration.ini -j 2
set -euo pipefail
build=$1 rounds=$2
shift 2
eeh=$build/eeh
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
run() { # $1 = label, then extra args: wall seconds on stdout
    local t0 t1 label=$1
    shift
    t0=$(date +%s.%N)
    "$eeh" "$@" --out "$out/$label" --quiet > /dev/null 2>&1 || { echo "bench_oneway_cli: '$eeh $*' failed" >&2; exit 1; }
    t1=$(date +%s.%N)
    echo "$t1 - $t0" | bc -l
}
median() { sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }
ta=() tt=() rr=()
for ((r = 0; r < rounds; r++)); do
    if ((r % 2 == 0)); then
        a=$(run auto "$@" --set eeh.oneway_method=auto); t=$(run time "$@" --set eeh.oneway_method=time)
    else
        t=$(run time "$@" --set eeh.oneway_method=time); a=$(run auto "$@" --set eeh.oneway_method=auto)
    fi
    ta+=("$a") tt+=("$t") rr+=("$(echo "$a / $t" | bc -l)")
done
echo "bench_oneway_cli: eeh $*: load average $(cut -d' ' -f1 /proc/loadavg) on $(nproc) cores, $rounds rounds"
printf 'auto (fast path) %8.3f s   time stepping %8.3f s   auto / time %.3f (median of per-round ratios)\n' \
    "$(printf '%s\n' "${ta[@]}" | median)" "$(printf '%s\n' "${tt[@]}" | median)" "$(printf '%s\n' "${rr[@]}" | median)"

#!/usr/bin/env bash
# no_gnuplot.sh EEH SOURCE_DIR TMP: one behaviour without gnuplot (issue 20,
# item 20). Every command that plots (simulate --plot, irregularity, a
# study's report) writes everything else, leaves the plots out, says so in
# one stderr line "eeh: warning: gnuplot not found ..." and exits 0. Before,
# `simulate --plot` failed (exit 1, nothing written) while optimize skipped
# its plots without a word. gnuplot is hidden by running eeh with a PATH
# that has none (eeh itself needs no PATH).
set -euo pipefail
eeh=$1 tmp=$3
rm -rf "$tmp"
mkdir -p "$tmp/empty"
cd "$tmp"
fail() { echo "FAIL: $*"; exit 1; }
warn='^eeh: warning: gnuplot not found in PATH: the plots are left out, every other file is written'
quick=(--set vehicle.speed=0 --set solver.duration=0.05)

rc=0; PATH="$tmp/empty" "$eeh" simulate "${quick[@]}" --plot --out sim --quiet 2>err || rc=$?
[ "$rc" = 0 ] || fail "simulate --plot without gnuplot: exit $rc: $(cat err)"
[ "$(wc -l <err)" = 1 ] && grep -Eq "$warn" err || fail "simulate --plot: stderr is not the one warning: $(cat err)"
[ -s sim/summary.json ] && [ -s sim/trace.csv ] || fail "simulate --plot: summary.json / trace.csv missing"
! ls sim/*.png >/dev/null 2>&1 || fail "simulate --plot: a plot was written without gnuplot"

rc=0; PATH="$tmp/empty" "$eeh" irregularity --length 400 --out irr >out 2>err || rc=$?
[ "$rc" = 0 ] || fail "irregularity without gnuplot: exit $rc: $(cat err)"
[ "$(wc -l <err)" = 1 ] && grep -Eq "$warn" err || fail "irregularity: stderr is not the one warning: $(cat err)"
[ -s irr/irregularity_sample.csv ] && [ -s irr/irregularity_psd.csv ] || fail "irregularity: CSVs missing"
! ls irr/*.png >/dev/null 2>&1 || fail "irregularity: a plot was written without gnuplot"
grep -q "plots" out && fail "irregularity says it wrote plots: $(cat out)"

cat >an.ini <<'INI'
[run]
kind = analytic
[variable analytic.x]
lower = -5
upper = 5
[objective]
minimize = analytic_f
[study]
algorithm = none
local_maxeval = 20
slice_points = 3
INI
rc=0; PATH="$tmp/empty" "$eeh" optimize an.ini --out opt --quiet 2>err || rc=$?
[ "$rc" = 0 ] || fail "optimize without gnuplot: exit $rc: $(cat err)"
[ "$(wc -l <err)" = 1 ] && grep -Eq "$warn" err || fail "optimize: stderr is not the one warning: $(cat err)"
[ -s opt/report.json ] && [ -s opt/report.md ] || fail "optimize: report missing"
! ls opt/*.png >/dev/null 2>&1 || fail "optimize: a plot was written without gnuplot"

# with gnuplot (when installed): no warning
if command -v gnuplot >/dev/null; then
  "$eeh" simulate "${quick[@]}" --plot --out sim2 --quiet 2>err
  [ ! -s err ] || fail "simulate --plot with gnuplot: stderr: $(cat err)"
  ls sim2/*.png >/dev/null 2>&1 || fail "simulate --plot with gnuplot wrote no plot"
fi
echo "ok: no gnuplot: plots left out with one warning (simulate --plot, irregularity, optimize); exit 0"

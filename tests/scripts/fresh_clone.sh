#!/usr/bin/env bash
# fresh_clone.sh EEH SOURCE_DIR TMP: the committed references stay
# references. In a fresh `git clone` of the repository (its committed
# state), run the README's main job (`eeh optimize`, no arguments) and the
# other commands with their default output, then `eeh check` of the
# committed default report: `git status --porcelain` must stay empty (every
# command writes to the git-ignored working folder out/, never to results/).
# The README's second command (ctest) builds into the git-ignored build/.
# Exit 77 (ctest SKIP) when the source is not a git checkout.
set -euo pipefail
eeh=$1 src=$2 tmp=$3
command -v git >/dev/null && git -C "$src" rev-parse --git-dir >/dev/null 2>&1 || { echo "skip: not a git checkout"; exit 77; }
rm -rf "$tmp"
mkdir -p "$tmp"
git clone -q --no-hardlinks "$src" "$tmp/clone"
cd "$tmp/clone"
fail() { echo "FAIL: $*"; exit 1; }
"$eeh" optimize --quiet
[ -f out/default/report.json ] || fail "eeh optimize did not write out/default/report.json"
"$eeh" simulate --quiet --plot
[ -f out/default/simulate/summary.json ] || fail "eeh simulate did not write out/default/simulate/"
"$eeh" irregularity --length 400 >/dev/null
[ -f out/default/irregularity/irregularity_sample.csv ] || fail "eeh irregularity did not write out/default/irregularity/"
"$eeh" check results/default/report.json >/dev/null || fail "eeh check results/default/report.json"
st=$(git status --porcelain --untracked-files=all)
[ -z "$st" ] || fail "git status is not clean after the README's commands:
$st"
echo "ok: git status clean; outputs in out/ ($(find out -type f | wc -l) files)"

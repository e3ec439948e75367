#!/usr/bin/env bash
# layers.sh EEH SOURCE_DIR TMP: the house has no circle between folders and
# the study core names no kind (issue 21 follow-ups 2 and 3). The folder graph
# of tests/scripts/include-graph (includes and link-time calls, over the
# objects of EEH's build folder) must print "circles: none"; before follow-up
# 3 it printed "circle of 3: model observe solve" (model/assemble.c included
# observe/channels.h for EEH_CH_COUNT). No file of src/study/core/ compares
# a command with a kind's name; before follow-up 2 engine.c had
# strcmp(e->command, "scan") for its progress line.
set -euo pipefail
eeh=$1 src=$2
fail() { echo "FAIL: $*"; exit 1; }
command -v python3 >/dev/null || { echo "no python3: skipped"; exit 77; }
build=$(dirname "$eeh")
out=$(cd "$src" && python3 tests/scripts/include-graph "$build")
folders=$(printf '%s\n' "$out" | sed -n '/^== folders of src/,/^== /p')
printf '%s\n' "$folders" | grep -q '^  circles: none$' ||
    fail "a circle between folders: $(printf '%s\n' "$folders" | grep 'circle')"
if grep -nE 'command, "(optimize|scan|pareto|calibrate|confirm|nominal)"' "$src"/src/study/core/*.c; then
    fail "src/study/core/ names a kind (above)"
fi
echo "ok: no circle between folders; core names no kind"

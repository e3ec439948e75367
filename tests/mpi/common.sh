# tests/mpi/common.sh: what the MPI tests share (sourced; bash).
#   MPIEXEC: the launcher CMake found (MPIEXEC_EXECUTABLE)
# CI runs as root: Open MPI refuses that unless told (both variables, or --allow-run-as-root).
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
mpi_extra=()
# more ranks than cores (3 on the 2-core CI machine): Open MPI needs --oversubscribe
if "$MPIEXEC" --version 2>&1 | grep -Eq "Open MPI|OpenRTE|open-mpi"; then mpi_extra=(--oversubscribe); fi
mpi() { # mpi N COMMAND...
  local n=$1; shift
  "$MPIEXEC" -np "$n" "${mpi_extra[@]}" "$@"
}
# A journal without the columns that are not results: summary wall_time (each
# evaluation's own wall-clock time) and the record checksum that covers it.
# Everything else (seq, status, x, every figure as %.17g, reason), line by
# line in file order.
journal_results() {
  awk -F'\t' 'NR == 2 { for (i = 1; i <= NF; i++) if ($i == "wall_time") w = i }
              NR >= 2 { out = ""; for (i = 1; i < NF; i++) if (i != w) out = out (i > 1 ? "\t" : "") $i; print out }' "$1"
}
same_journal() { # A B: same results, record for record
  if ! diff <(journal_results "$1") <(journal_results "$2") > journal.diff; then
    echo "FAIL: $1 and $2 differ:"; head -n 20 journal.diff; exit 1
  fi
  [ "$(wc -l < "$1")" -gt 2 ] || { echo "FAIL: $1 has no record"; exit 1; }
}
# A report (JSON) without what depends on the run rather than the study:
# wall times, the thread count, companion-run counts (per process).
same_report() { # A B KEY: member KEY of both reports is the same (numbers as written)
  python3 - "$1" "$2" "$3" <<'PY'
import json, sys
skip = {"wall_time", "confirm_time", "threads", "companion_runs"}
def strip(v):
    if isinstance(v, dict): return {k: strip(x) for k, x in v.items() if k not in skip}
    if isinstance(v, list): return [strip(x) for x in v]
    return v
a, b = (json.load(open(p), parse_float=str) for p in sys.argv[1:3])
ka, kb = strip(a.get(sys.argv[3])), strip(b.get(sys.argv[3]))
if ka is None or ka != kb:
    print("FAIL: %s of %s and %s differ:\n  %s\n  %s" % (sys.argv[3], sys.argv[1], sys.argv[2], ka, kb)); sys.exit(1)
PY
}
# The scan the fault and resume tests interrupt: a two-way grid of N designs
# over the lever ratio (written to ./scan.ini).
scan_ini() { # N
  cat > scan.ini <<INI
[lever]
EI = 1000
[variable lever.ratio]
lower = 1
upper = 12
[objective]
maximize = paf
[scan]
method = grid
points = $1
INI
}
complete() { # FILE: whole records in a journal (lines after the two header lines)
  [ -f "$1" ] || { echo 0; return; }
  local l; l=$(wc -l < "$1"); echo $(( l > 2 ? l - 2 : 0 ))
}

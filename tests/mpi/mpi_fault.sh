#!/usr/bin/env bash
# tests/mpi/mpi_fault.sh EEH MPIEXEC TMP (registered only in -DEEH_MPI=ON builds):
# with the launcher told to keep the job alive (Open MPI: mpirun
# --enable-recovery), a worker rank that dies in the middle of a scan loses
# only the jobs it held: rank 0 hands them to the ranks left, says so in one
# line, and the scan ends with the journal of the uninterrupted threaded run,
# record for record (docs/cluster.md, "Faults").
#  1. kill -9 of rank 2: seen at once (same machine: its process is gone).
#  2. SIGSTOP of rank 2 with EEH_MPI_TIMEOUT=3: seen as silent after 3 s (the
#     path of a rank on another node); SIGCONT afterwards lets it end.
set -euo pipefail
eeh=$1 MPIEXEC=$2 tmp=$3
here=$(cd "$(dirname "$0")" && pwd)
. "$here/common.sh"
if ! "$MPIEXEC" --version 2>&1 | grep -Eq "Open MPI|OpenRTE|open-mpi"; then
  echo "SKIP: not Open MPI's mpirun (--enable-recovery)"; exit 77
fi
rm -rf "$tmp" && mkdir -p "$tmp" && cd "$tmp"

n=24
scan_ini "$n"
"$eeh" scan scan.ini --out thr -j 2 -q
rank_pid() { # OUT RANK: the pid of that rank of the job writing to OUT
  for p in $(pgrep -f "scan scan.ini --out $1" || true); do
    if tr '\0' '\n' < /proc/$p/environ 2>/dev/null | grep -qx "OMPI_COMM_WORLD_RANK=$2"; then echo "$p"; return; fi
  done
}
start() { # OUT [ENV...]: the scan on 3 ranks in the background; $job = the launcher
  local out=$1; shift
  env "$@" "$MPIEXEC" -np 3 "${mpi_extra[@]}" --enable-recovery "$eeh" scan scan.ini --out "$out" > "$out.out" 2>&1 &
  job=$!
  for _ in $(seq 1 600); do
    [ "$(complete "$out/journal-scan.tsv")" -ge 4 ] && break
    kill -0 $job 2>/dev/null || break
    sleep 0.1
  done
}
check() { # OUT HOW: the scan finished whole, said which rank it lost, same journal as threads
  local out=$1 how=$2
  grep -q "^$n of $n designs evaluated" "$out.out" || { echo "FAIL ($how): the scan did not finish"; cat "$out.out"; exit 1; }
  local line; line=$(grep "MPI rank 2 (pid [0-9]* on .*) lost: " "$out.out") ||
    { echo "FAIL ($how): no line about the lost rank"; cat "$out.out"; exit 1; }
  # what rank 2 held when it was lost (the job it ran, at most one queued) ran again
  case $line in *"; 1 job it held runs again"* | *"; 2 jobs it held run again"*) ;;
    *) echo "FAIL ($how): '$line'"; exit 1 ;; esac
  same_journal "$out/journal-scan.tsv" thr/journal-scan.tsv
  same_report "$out/scan.json" thr/scan.json best
  echo "$how: $line; journal = threaded run's ($n records)"
}

# 1. kill -9
start kill
victim=$(rank_pid kill 2)
[ -n "$victim" ] || { echo "FAIL: no rank 2 to kill (the scan ended too early?)"; cat kill.out; exit 1; }
kept=$(complete kill/journal-scan.tsv)
kill -9 "$victim"
[ "$kept" -lt "$n" ] || { echo "FAIL: the scan had ended before the kill"; exit 1; }
wait $job || { echo "FAIL: mpirun --enable-recovery failed after a worker was killed"; cat kill.out; exit 1; }
check kill "kill -9 of rank 2 after $kept records"

# 2. a silent rank (stopped): given up after EEH_MPI_TIMEOUT seconds
start stop EEH_MPI_TIMEOUT=3
victim=$(rank_pid stop 2)
[ -n "$victim" ] || { echo "FAIL: no rank 2 to stop (the scan ended too early?)"; cat stop.out; exit 1; }
kept=$(complete stop/journal-scan.tsv)
kill -STOP "$victim"
[ "$kept" -lt "$n" ] || { echo "FAIL: the scan had ended before the stop"; exit 1; }
r0=$(rank_pid stop 0)
for _ in $(seq 1 1200); do [ -d /proc/$r0 ] || break; sleep 0.1; done # rank 0 done
kill -CONT "$victim" # it ends by itself: the stop rank 0 sent it, or rank 0 gone
wait $job || { echo "FAIL: mpirun --enable-recovery failed after a worker was stopped"; cat stop.out; exit 1; }
grep -q "lost: silent for [0-9]* s" stop.out || { echo "FAIL: the stopped rank was not seen silent"; cat stop.out; exit 1; }
# continued after rank 0 ended, it finds rank 0's STOP and says so, instead of "rank 0 lost" and an MPI_Abort
if grep -q "rank 0 (pid [0-9]* on .*) lost\|MPI_ABORT was invoked" stop.out; then
  echo "FAIL: the continued rank reported rank 0 lost / aborted after a finished study"; cat stop.out; exit 1
fi
check stop "SIGSTOP of rank 2 after $kept records (EEH_MPI_TIMEOUT=3)"

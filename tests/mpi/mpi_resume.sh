#!/usr/bin/env bash
# tests/mpi/mpi_resume.sh EEH MPIEXEC TMP (registered only in -DEEH_MPI=ON builds):
# a worker rank killed (SIGKILL) in the middle of `mpirun -np 3 eeh scan`
# ends the whole job (Open MPI's default); every record journaled before is
# kept, and `--resume` under mpirun again redoes none of them: it simulates
# exactly the designs the journal lacks, and the finished journal is the one
# of an uninterrupted threaded run (docs/cluster.md, "Faults").
set -euo pipefail
eeh=$1 MPIEXEC=$2 tmp=$3
here=$(cd "$(dirname "$0")" && pwd)
. "$here/common.sh"
rm -rf "$tmp" && mkdir -p "$tmp" && cd "$tmp"

n=24
scan_ini "$n"

mpi 3 "$eeh" scan scan.ini --out kill -q > run1.out 2>&1 &
job=$!
# wait for a few records, then kill rank 2 (a worker) with SIGKILL
for _ in $(seq 1 600); do
  [ "$(complete kill/journal-scan.tsv)" -ge 4 ] && break
  kill -0 $job 2>/dev/null || break
  sleep 0.1
done
victim=""
for p in $(pgrep -f "scan scan.ini --out kill" || true); do
  if tr '\0' '\n' < /proc/$p/environ 2>/dev/null | grep -qx "OMPI_COMM_WORLD_RANK=2"; then victim=$p; fi
done
[ -n "$victim" ] || { echo "FAIL: no rank 2 to kill (the scan ended too early?)"; cat run1.out; exit 1; }
kill -9 "$victim"
rc=0; wait $job || rc=$?
[ $rc -ne 0 ] || { echo "FAIL: mpirun exited 0 after a rank was killed"; exit 1; }
kept=$(complete kill/journal-scan.tsv)
echo "rank 2 killed: mpirun exit $rc, $kept of $n designs journaled"
[ "$kept" -ge 4 ] && [ "$kept" -lt "$n" ] || { echo "FAIL: $kept records kept (want 4..$((n - 1)))"; exit 1; }

# resume under mpirun: the journaled designs come from the journal, the rest is simulated
mpi 3 "$eeh" scan scan.ini --out kill --resume > run2.out 2>&1 || { echo "FAIL: resume"; cat run2.out; exit 1; }
line=$(grep "evaluations simulated" run2.out)
want="$((n - kept)) evaluations simulated ($kept from the journal, "
case $line in "$want"*) ;; *) echo "FAIL: resume said '$line', want '$want...'"; exit 1 ;; esac
"$eeh" scan scan.ini --out thr -j 2 -q
# the study journals in seq order, so what survived is a prefix, and the
# resumed run continues it: the journal of the uninterrupted threaded run
same_journal kill/journal-scan.tsv thr/journal-scan.tsv
echo "resume: $line"

# A clean stop: SIGUSR1 to mpirun, which forwards it; rank 0 stops the study,
# writes the best-so-far report and exits 130 (mpirun too); --resume finishes
# with the records of the uninterrupted run.
"$MPIEXEC" -np 3 "${mpi_extra[@]}" "$eeh" scan scan.ini --out usr1 > run3.out 2>&1 &
job=$! # the launcher itself (not a subshell): the signal goes to it
for _ in $(seq 1 600); do
  [ "$(complete usr1/journal-scan.tsv)" -ge 4 ] && break
  kill -0 $job 2>/dev/null || break
  sleep 0.1
done
kill -0 $job 2>/dev/null || { echo "FAIL: the launcher ended before the stop"; cat run3.out; exit 1; }
kill -USR1 $job
rc=0; wait $job || rc=$?
[ $rc -eq 130 ] || { echo "FAIL: mpirun exit $rc after SIGUSR1, want 130"; cat run3.out; exit 1; }
grep -q "interrupted; best so far reported" run3.out || { echo "FAIL: no interruption message"; cat run3.out; exit 1; }
[ -f usr1/scan.json ] || { echo "FAIL: no best-so-far report"; exit 1; }
stopped=$(complete usr1/journal-scan.tsv)
mpi 3 "$eeh" scan scan.ini --out usr1 --resume -q
# a stop cancels the jobs not started (a queued one, say design 9) while later
# ones finish: the journal then has the same records, the cancelled design
# with a later seq number (docs/parallel.md); compare the records without seq
diff <(journal_results usr1/journal-scan.tsv | cut -f2- | sort) <(journal_results thr/journal-scan.tsv | cut -f2- | sort) \
  > usr1.diff || { echo "FAIL: after the stop and --resume the records differ:"; head -n 5 usr1.diff; exit 1; }
echo "SIGUSR1: clean stop after $stopped of $n designs (exit 130, report written); --resume completes the same records"

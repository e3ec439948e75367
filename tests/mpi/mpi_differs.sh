#!/usr/bin/env bash
# tests/mpi/mpi_differs.sh EEH MPIEXEC TMP (registered only in -DEEH_MPI=ON builds):
# ranks that do not read the same problem (the file differs on some node, or
# is missing there) stop before anything runs: rank 0 prints the one-line
# error, exit 2, no output folder (docs/cluster.md, "Files"). Open MPI's
# MPMD form starts rank 0 in one folder and the workers in another, each with
# its own P.ini at the same relative path.
set -euo pipefail
eeh=$1 MPIEXEC=$2 tmp=$3
here=$(cd "$(dirname "$0")" && pwd)
. "$here/common.sh"
if ! "$MPIEXEC" --version 2>&1 | grep -Eq "Open MPI|OpenRTE|open-mpi"; then
  echo "SKIP: not Open MPI's mpirun (MPMD with -wdir)"; exit 77
fi
rm -rf "$tmp" && mkdir -p "$tmp/a" "$tmp/b" "$tmp/c" && cd "$tmp"
problem() { # EI
  printf '[lever]\nEI = %s\n[variable lever.ratio]\nlower = 1\nupper = 12\n[objective]\nmaximize = paf\n[scan]\nmethod = grid\npoints = 4\n' "$1"
}
problem 1000 > a/P.ini
problem 1200 > b/P.ini # another EI on the workers' "node"
# c/ has no P.ini
want="eeh: P.ini: the problem is not the same on every MPI rank (a file missing or different on some node); every rank must read the same files at the same paths"
for case in b c; do
  rc=0
  "$MPIEXEC" "${mpi_extra[@]}" -np 1 -wdir "$tmp/a" "$eeh" scan P.ini --out o : \
    -np 2 -wdir "$tmp/$case" "$eeh" scan P.ini --out o > $case.out 2> $case.err || rc=$?
  [ $rc -eq 2 ] || { echo "FAIL ($case): mpirun exit $rc, want 2"; cat $case.out $case.err; exit 1; }
  # rank 0's one line comes first; Open MPI's own banner about the exit may follow
  first=$(grep -m1 "^eeh: " $case.err || true)
  [ "$first" = "$want" ] || { echo "FAIL ($case): '$first'"; cat $case.err; exit 1; }
  [ "$(grep -c '^eeh: ' $case.err)" -eq 1 ] || { echo "FAIL ($case): more than one eeh line"; cat $case.err; exit 1; }
  [ ! -e "$tmp/a/o" ] && [ ! -e "$tmp/$case/o" ] || { echo "FAIL ($case): an output folder was made"; exit 1; }
done
# the same file everywhere: accepted (the check is not always failing)
cp a/P.ini b/P.ini
"$MPIEXEC" "${mpi_extra[@]}" -np 1 -wdir "$tmp/a" "$eeh" scan P.ini --out o -q : \
  -np 2 -wdir "$tmp/b" "$eeh" scan P.ini --out o -q || { echo "FAIL: the same problem refused"; exit 1; }
[ -f a/o/scan.json ] && [ ! -e b/o ] || { echo "FAIL: rank 0 did not write the report, or a worker wrote"; exit 1; }
echo "mpi_differs: a different and a missing P.ini on the workers: the one-line error, exit 2, no output; the same file runs"

#!/usr/bin/env bash
# mpi_without_mpi.sh EEH SOURCE_DIR TMP: the build without MPI under an MPI
# launcher (issue 20, item 20). Each rank would run the whole command and
# the ranks raced for the output folder ("output folder in use"); now rank
# 0 says the build has no MPI, every rank exits 2, nothing is written. The
# launcher's environment is set by hand (Open MPI, PMI, PMIx), then mpirun
# itself when installed. `eeh --version` names the backends. Skipped (77)
# in a build with MPI (tests/mpi cover it).
set -euo pipefail
eeh=$1 tmp=$3
"$eeh" --version >ver
grep -q "^backends: .*threads" ver || { echo "FAIL: eeh --version names no backends: $(cat ver)"; exit 1; }
grep -q "mpi (under mpirun" ver && { echo "skip: a build with MPI"; exit 77; }
grep -q "no MPI" ver || { echo "FAIL: --version does not say the build has no MPI: $(cat ver)"; exit 1; }
rm -rf "$tmp"
mkdir -p "$tmp"
cd "$tmp"
fail() { echo "FAIL: $*"; exit 1; }
msg='^eeh: this eeh was built without MPI but runs under an MPI launcher'
check() { # check EXPECT_LINES ENV... : eeh simulate under that environment
  local lines=$1; shift
  local rc=0
  env "$@" "$eeh" simulate --set vehicle.speed=0 --set solver.duration=0.05 --out o --quiet 2>err || rc=$?
  [ "$rc" = 2 ] || fail "$*: exit $rc (expected 2)"
  [ "$(wc -l <err)" = "$lines" ] || fail "$*: $(wc -l <err) stderr lines: $(cat err)"
  [ "$lines" = 0 ] || grep -Eq "$msg" err || fail "$*: $(cat err)"
  [ ! -e o ] || fail "$*: wrote o/"
}
check 1 OMPI_COMM_WORLD_SIZE=2 OMPI_COMM_WORLD_RANK=0
grep -q "(rank 0 of 2)" err || fail "no rank: $(cat err)"
check 0 OMPI_COMM_WORLD_SIZE=2 OMPI_COMM_WORLD_RANK=1
check 1 PMI_RANK=0 PMI_SIZE=3
check 1 PMIX_RANK=0
# one rank is a plain run
env OMPI_COMM_WORLD_SIZE=1 OMPI_COMM_WORLD_RANK=0 "$eeh" keys >/dev/null || fail "a single rank did not run"
if command -v mpirun >/dev/null; then
  extra=()
  mpirun --version 2>&1 | grep -Eq "Open MPI|OpenRTE" && extra=(--oversubscribe)
  rc=0
  OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 timeout 120 mpirun -np 2 "${extra[@]}" \
    "$eeh" simulate --set vehicle.speed=0 --set solver.duration=0.05 --out m --quiet >out 2>err || rc=$?
  [ "$rc" != 0 ] || fail "mpirun -np 2: exit 0"
  grep -Eq "${msg#^}" err || fail "mpirun -np 2: no message: $(cat err)"
  grep -q "in use" err && fail "mpirun -np 2: the ranks raced for the folder: $(cat err)"
  [ ! -e m ] || fail "mpirun -np 2: wrote m/"
fi
echo "ok: the build without MPI refuses to run as several ranks"

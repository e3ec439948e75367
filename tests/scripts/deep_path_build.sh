#!/usr/bin/env bash
# deep_path_build.sh EEH SOURCE_DIR TMP: the build does not depend on the
# clone's path (issue 20, item 15). The tests compile the source and build
# paths into themselves (EEH_SOURCE_DIR, EEH_TEST_TMP, EEH_BIN); buffers
# sized for short paths made gcc's -Wformat-truncation fail the -Werror
# build in a clone whose path was longer than about 50 characters. Here the
# tree is configured through a path of 300 characters or more (a symlink
# to SOURCE_DIR: CMake keeps the path it is given) with the project's
# Release flags and -Werror, and every translation unit into which that
# path is compiled is compiled (to /dev/null: nothing is linked or run).
set -euo pipefail
src=$2 tmp=$3
command -v python3 >/dev/null || { echo "skip: python3 needed to read compile_commands.json"; exit 77; }
rm -rf "$tmp"
# A clone path of at least 300 characters (six times the ~50 at which the
# build used to fail, beyond the library's own 255-character limit on the
# paths it opens), whatever the length of TMP.
deep="$tmp/clone-of-eeh"
while [ ${#deep} -lt 300 ]; do deep="$deep/dddddddddddddddddddddddddddddd"; done
mkdir -p "$deep"
ln -s "$(cd "$src" && pwd)" "$deep/eeh"
echo "clone path: ${#deep} + 4 characters"
cmake -S "$deep/eeh" -B "$deep/build" -DCMAKE_BUILD_TYPE=Release -DEEH_WERROR=ON -DEEH_MPI=OFF \
  -DCMAKE_EXPORT_COMPILE_COMMANDS=ON >/dev/null
python3 - "$deep" "$deep/build/compile_commands.json" <<'PY'
import json, shlex, subprocess, sys
deep, db = sys.argv[1], sys.argv[2]
units = [e for e in json.load(open(db)) if any(a.startswith("-D") and deep in a for a in shlex.split(e["command"]))]
if not units:
    sys.exit("FAIL: no translation unit has the clone's path compiled in (the check would prove nothing)")
bad = 0
for e in units:
    argv = shlex.split(e["command"])
    argv[argv.index("-o") + 1] = "/dev/null"
    r = subprocess.run(argv, cwd=e["directory"], capture_output=True, text=True)
    if r.returncode != 0 or "-Werror" not in argv:
        bad += 1
        print("FAIL:", e["file"].replace(deep, "DEEP"))
        print(r.stderr.replace(deep, "DEEP")[:2000])
print(f"{len(units)} translation units with the clone's path compiled in; {bad} failed")
sys.exit(1 if bad else 0)
PY

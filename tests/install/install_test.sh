#!/usr/bin/env bash
# install_test.sh BUILD_DIR SOURCE_DIR CC [CFLAGS [PYTHON]]: install the built eeh
# into a temporary prefix (`cmake --install BUILD_DIR --prefix TMP`) and use
# it as another project would:
#   1. the installed layout: headers, both libraries, CMake package,
#      pkg-config file, man page, bash completion, the command;
#   1b. the installed problems found by name from another directory
#      (`eeh problems`, `eeh optimize fig10b_ei_peak` = results/default),
#      ./problems first, EEH_PROBLEM_PATH, a moved prefix; the docs;
#   2. the public headers include no third-party header;
#   3. tests/install/consumer built with find_package(eeh) against eeh::eeh
#      (shared) and eeh::eeh_static, and run;
#   4. the same program built with `pkg-config --cflags --libs eeh`, run,
#      and checked to have loaded the installed libeeh.so; the C example of
#      docs/library.md built the same way and run;
#   5. with PYTHON: the installed Python module imports from the prefix and
#      loads the installed libeeh.so by itself; `pip install --no-build-isolation
#      --no-deps --no-index` of a copy of python/ works offline (if pip is
#      there) and carries the project's version; in a venv
#      (--system-site-packages) the pip-installed module finds the installed
#      libeeh by pkg-config with no EEH_LIBRARY, and without any libeeh
#      says what to install.
# Exit 0 only if all hold; the temporary prefix is removed. (No `cmd | grep -q`:
# with pipefail, grep's early exit can fail the pipeline.)
set -euo pipefail
build=$1 src=$2 cc=$3 cflags=${4:-} py=${5:-}
tmp=$(mktemp -d "${TMPDIR:-/tmp}/eeh-install-test.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
prefix=$tmp/prefix
fail() { echo "install_test: FAIL: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$prefix" >"$tmp/install.log" || { cat "$tmp/install.log"; fail "cmake --install"; }

# 1. layout (libdir is lib or lib/<multiarch>, as GNUInstallDirs chose)
pc=$(find "$prefix" -name eeh.pc -path '*/pkgconfig/*' | head -n 1)
[ -n "$pc" ] || fail "no eeh.pc installed"
libdir=$(dirname "$(dirname "$pc")")
for f in bin/eeh include/eeh/eeh.h include/eeh/api.h include/eeh/version.h share/man/man1/eeh.1 \
         share/bash-completion/completions/eeh; do
  [ -f "$prefix/$f" ] || fail "$f not installed"
done
for f in libeeh.a libeeh.so cmake/eeh/eehConfig.cmake cmake/eeh/eehConfigVersion.cmake cmake/eeh/eehTargets.cmake; do
  [ -e "$libdir/$f" ] || fail "${libdir#"$prefix"/}/$f not installed"
done
[ -z "$(find "$prefix/include" -name '*.in')" ] || fail "a template was installed among the headers"
"$prefix/bin/eeh" --version >"$tmp/version" && grep -q "^eeh " "$tmp/version" || fail "installed eeh --version"
echo "install_test: layout ok ($(cd "$prefix" && find . -type f | wc -l) files; libdir ${libdir#"$prefix"/})"

# 1b. the installed problems, found by name from any directory (no
# ./problems there, no EEH_PROBLEM_PATH), and the documentation
for f in share/eeh/problems/fig10b_ei_peak.ini share/eeh/problems/paper/fig10b_ei_peak.ini share/doc/eeh/README.md \
         share/doc/eeh/docs/problem-format.md share/doc/eeh/docs/python.md; do
  [ -f "$prefix/$f" ] || fail "$f not installed"
done
mkdir "$tmp/run"
(cd "$tmp/run" && env -u EEH_PROBLEM_PATH "$prefix/bin/eeh" problems --paths >"$tmp/problems") || fail "eeh problems"
grep -qx "fig10b_ei_peak  *$prefix/share/eeh/problems/fig10b_ei_peak.ini" "$tmp/problems" ||
  { cat "$tmp/problems"; fail "eeh problems does not list the installed fig10b_ei_peak"; }
grep -q "^paper/fig10b_ei_peak " "$tmp/problems" || fail "eeh problems does not list paper/fig10b_ei_peak"
[ "$(wc -l <"$tmp/problems")" -eq "$(find "$src/problems" -name '*.ini' | wc -l)" ] ||
  fail "eeh problems lists $(wc -l <"$tmp/problems") problems, the source tree has $(find "$src/problems" -name '*.ini' | wc -l)"
# the paper's problem by name: the same optimum as the committed reference of
# the same file (results/default: the built-in problem is its bytes); the
# computation is deterministic, so equal to 1e-12 relative
(cd "$tmp/run" && env -u EEH_PROBLEM_PATH "$prefix/bin/eeh" optimize fig10b_ei_peak --quiet) || fail "eeh optimize fig10b_ei_peak (installed, by name)"
[ -f "$tmp/run/out/fig10b_ei_peak/report.json" ] || fail "eeh optimize fig10b_ei_peak wrote no out/fig10b_ei_peak/report.json"
got=$(jq -r .optimum.objective.value "$tmp/run/out/fig10b_ei_peak/report.json")
want=$(jq -r .optimum.objective.value "$src/results/default/report.json")
awk -v g="$got" -v w="$want" 'BEGIN { d = g - w; if (d < 0) d = -d; exit !(d <= 1e-12 * w) }' ||
  fail "installed fig10b_ei_peak: PAF $got, the committed results/default/report.json $want"
# ./problems comes first, then EEH_PROBLEM_PATH replaces the installed directory
mkdir -p "$tmp/run/problems" "$tmp/alt"
printf '; local copy\n[run]\nkind = analytic\n' >"$tmp/run/problems/fig10b_ei_peak.ini"
printf '; alternative\n[run]\nkind = analytic\n' >"$tmp/alt/only_alt.ini"
(cd "$tmp/run" && EEH_PROBLEM_PATH="$tmp/alt" "$prefix/bin/eeh" problems --paths >"$tmp/problems2") || fail "eeh problems (EEH_PROBLEM_PATH)"
[ "$(cat "$tmp/problems2")" = "$(printf 'fig10b_ei_peak            problems/fig10b_ei_peak.ini\nonly_alt                  %s/alt/only_alt.ini' "$tmp")" ] ||
  { cat "$tmp/problems2"; fail "lookup order: ./problems, then EEH_PROBLEM_PATH instead of the installed problems"; }
# a moved prefix still finds its problems (looked for next to the binary)
mv "$prefix" "$tmp/moved"
(cd "$tmp" && env -u EEH_PROBLEM_PATH "$tmp/moved/bin/eeh" problems --paths >"$tmp/problems3") || fail "eeh problems (moved prefix)"
grep -qx "fig10b_ei_peak  *$tmp/moved/share/eeh/problems/fig10b_ei_peak.ini" "$tmp/problems3" ||
  { cat "$tmp/problems3"; fail "a moved prefix does not find its problems"; }
mv "$tmp/moved" "$prefix"
echo "install_test: installed problems found by name; optimum of fig10b_ei_peak $got = reference; docs installed"

# 2. public headers: only standard C / POSIX headers and eeh's own
allowed='^(stddef|stdint|stdio|stdlib|signal|string|stdbool|stdarg)\.h$'
while IFS= read -r inc; do
  h=${inc#*<}; h=${h%%>*}
  [[ $h =~ $allowed ]] || fail "public header includes <$h>: $inc"
done < <(grep -h '^#include <' "$prefix"/include/eeh/*.h || true)
echo "install_test: public headers include only standard headers"

# 3. find_package(eeh)
cmake -S "$src/tests/install/consumer" -B "$tmp/cm" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_C_COMPILER="$cc" \
  -DCMAKE_C_FLAGS="$cflags" -DCMAKE_BUILD_TYPE=Release >"$tmp/cm.log" 2>&1 || { cat "$tmp/cm.log"; fail "find_package(eeh) configure"; }
cmake --build "$tmp/cm" >"$tmp/cmb.log" 2>&1 || { cat "$tmp/cmb.log"; fail "find_package(eeh) build"; }
"$tmp/cm/consumer_shared" || fail "consumer_shared (eeh::eeh)"
"$tmp/cm/consumer_static" || fail "consumer_static (eeh::eeh_static)"
ldd "$tmp/cm/consumer_shared" >"$tmp/ldd" && grep -q "$libdir/libeeh.so" "$tmp/ldd" || fail "consumer_shared does not load the installed libeeh.so"
ldd "$tmp/cm/consumer_static" >"$tmp/ldd"
if grep -q libeeh "$tmp/ldd"; then fail "consumer_static loads libeeh.so"; fi
echo "install_test: find_package(eeh) consumers ok"

# 4. pkg-config
export PKG_CONFIG_PATH="$libdir/pkgconfig"
pkg-config --exists eeh || fail "pkg-config cannot read eeh.pc"
[ "$(pkg-config --modversion eeh)" = "$("$prefix/bin/eeh" --version | head -n 1 | cut -d' ' -f2)" ] || fail "eeh.pc version"
# shellcheck disable=SC2046,SC2086
"$cc" $cflags -o "$tmp/consumer_pc" "$src/tests/install/consumer/consumer.c" $(pkg-config --cflags --libs eeh) -lm \
  -Wl,-rpath,"$libdir" || fail "build with pkg-config"
"$tmp/consumer_pc" || fail "consumer built with pkg-config"
ldd "$tmp/consumer_pc" >"$tmp/ldd" && grep -q "$libdir/libeeh.so" "$tmp/ldd" || fail "consumer_pc does not load the installed libeeh.so"
echo "install_test: pkg-config consumer ok"
# ... and the complete example of docs/library.md, as written (run in the tree: it opens problems/)
awk '/^```c$/ {on = 1; next} /^```$/ {if (on) exit} on' "$src/docs/library.md" >"$tmp/doc_example.c"
[ -s "$tmp/doc_example.c" ] || fail "no \`\`\`c example in docs/library.md"
# shellcheck disable=SC2046,SC2086
"$cc" $cflags -o "$tmp/doc_example" "$tmp/doc_example.c" $(pkg-config --cflags --libs eeh) -Wl,-rpath,"$libdir" ||
  fail "docs/library.md example does not build"
(cd "$src" && "$tmp/doc_example" >"$tmp/doc_example.out") || fail "docs/library.md example failed"
grep -q '"paf":' "$tmp/doc_example.out" || fail "docs/library.md example printed no summary"
echo "install_test: docs/library.md example ok"

# 5. Python
[ -n "$py" ] || { echo "install_test: no python3, Python module not checked"; exit 0; }
lp=$(find "$prefix" -name _libpath.py -path '*/eeh/*' | head -n 1)
[ -n "$lp" ] || fail "no Python module installed (eeh/_libpath.py)"
pydir=$(dirname "$(dirname "$lp")")
check_py='
import sys, eeh
want_lib, want_version = sys.argv[1], sys.argv[2]
assert eeh.library_path().startswith(want_lib), (eeh.library_path(), want_lib)
assert eeh.version() == want_version, eeh.version()
d = eeh.simulate(set={"run.kind": "analytic", "analytic.x": 1.3, "analytic.y": -0.7})
assert abs(d["summary"]["analytic_f"] - 1.0) < 1e-9, d["summary"]["analytic_f"]
print("python: eeh", eeh.version(), "from", eeh.__file__, "with", eeh.library_path())
'
version=$("$prefix/bin/eeh" --version | head -n 1 | cut -d' ' -f2)
(cd "$tmp" && env -u EEH_LIBRARY -u EEH_BUILD_DIR PYTHONPATH="$pydir" "$py" -c "$check_py" "$libdir/libeeh.so" "$version") ||
  fail "installed Python module"
if "$py" -m pip --version >/dev/null 2>&1; then
  cp -r "$src/python" "$tmp/pysrc"
  rm -rf "$tmp/pysrc/build" "$tmp/pysrc"/*.egg-info
  "$py" -m pip install --quiet --no-build-isolation --no-deps --no-index --no-cache-dir --target "$tmp/pip" "$tmp/pysrc" \
    >"$tmp/pip.log" 2>&1 || { cat "$tmp/pip.log"; fail "pip install of python/"; }
  grep -qx "Version: $version" "$tmp"/pip/eeh-*.dist-info/METADATA || fail "python/pyproject.toml version is not $version"
  (cd "$tmp" && env -u EEH_BUILD_DIR EEH_LIBRARY="$libdir/libeeh.so" PYTHONPATH="$tmp/pip" "$py" -c "$check_py" "$libdir/libeeh.so" "$version") ||
    fail "pip-installed Python module"
  echo "install_test: pip install --no-build-isolation --no-deps of python/ ok"
  # in a virtual environment, offline: the module finds the installed libeeh
  # through pkg-config, no EEH_LIBRARY
  if "$py" -m venv --system-site-packages "$tmp/venv" >"$tmp/venv.log" 2>&1; then
    "$tmp/venv/bin/python" -m pip install --quiet --no-build-isolation --no-index --no-cache-dir "$tmp/pysrc" \
      >"$tmp/pip.log" 2>&1 || { cat "$tmp/pip.log"; fail "pip install ./python in a venv"; }
    (cd "$tmp" && env -u EEH_LIBRARY -u EEH_BUILD_DIR PKG_CONFIG_PATH="$libdir/pkgconfig" "$tmp/venv/bin/python" -c "$check_py" \
      "$libdir/libeeh.so.0" "$version") || fail "venv: the pip-installed module does not find the installed libeeh by pkg-config"
    # no libeeh anywhere the module looks (unless the system has one): the
    # ImportError says what to install
    if ! pkg-config --exists eeh 2>/dev/null && ! /sbin/ldconfig -p 2>/dev/null | grep -q libeeh; then
      (cd "$tmp" && env -u EEH_LIBRARY -u EEH_BUILD_DIR -u PKG_CONFIG_PATH "$tmp/venv/bin/python" -c \
        'import eeh; eeh.version()' >"$tmp/noload.out" 2>&1) && fail "venv: loaded a libeeh that is not installed"
      grep -q "ImportError: eeh: cannot load libeeh; install libeeh: the Debian package" "$tmp/noload.out" ||
        { cat "$tmp/noload.out"; fail "venv: no libeeh, and the error does not say what to install"; }
    fi
    echo "install_test: pip install ./python in a venv finds the installed libeeh (pkg-config) with no EEH_LIBRARY"
  else
    echo "install_test: no python3 -m venv, venv install not checked"
  fi
else
  echo "install_test: no pip, pip install not checked"
fi
echo "install_test: Python module ok"

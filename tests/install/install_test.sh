#!/usr/bin/env bash
# install_test.sh BUILD_DIR SOURCE_DIR CC [CFLAGS]: install the built eeh
# into a temporary prefix (`cmake --install BUILD_DIR --prefix TMP`) and use
# it as another project would:
#   1. the installed layout: headers, both libraries, CMake package,
#      pkg-config file, man page, bash completion, the command;
#   2. the public headers include no third-party header;
#   3. tests/install/consumer built with find_package(eeh) against eeh::eeh
#      (shared) and eeh::eeh_static, and run;
#   4. the same program built with `pkg-config --cflags --libs eeh`, run,
#      and checked to have loaded the installed libeeh.so.
# Exit 0 only if all hold; the temporary prefix is removed. (No `cmd | grep -q`:
# with pipefail, grep's early exit can fail the pipeline.)
set -euo pipefail
build=$1 src=$2 cc=$3 cflags=${4:-}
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
[ "$(pkg-config --modversion eeh)" = "$("$prefix/bin/eeh" --version | cut -d' ' -f2)" ] || fail "eeh.pc version"
# shellcheck disable=SC2046,SC2086
"$cc" $cflags -o "$tmp/consumer_pc" "$src/tests/install/consumer/consumer.c" $(pkg-config --cflags --libs eeh) -lm \
  -Wl,-rpath,"$libdir" || fail "build with pkg-config"
"$tmp/consumer_pc" || fail "consumer built with pkg-config"
ldd "$tmp/consumer_pc" >"$tmp/ldd" && grep -q "$libdir/libeeh.so" "$tmp/ldd" || fail "consumer_pc does not load the installed libeeh.so"
echo "install_test: pkg-config consumer ok"

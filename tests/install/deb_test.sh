#!/usr/bin/env bash
# deb_test.sh BUILD_DIR SOURCE_DIR: `cpack -G DEB` of the build tree (its
# CPackConfig.cmake, output into a temporary directory) gives
# eeh_VERSION_ARCH.deb, inspected without installing it (the system is not
# touched):
#   1. dpkg-deb -f: Package eeh, the project's version, Depends naming the
#      run-time libraries (SUNDIALS CVODE, NLopt, inih, jansson, LAPACK,
#      libc) and python3;
#   2. dpkg-deb -c: the command, man page, bash completion, both libraries,
#      headers, pkg-config file, CMake package, the Python module for the
#      system python3 (/usr/lib/python3*/dist-packages) naming the packaged
#      /usr/lib/libeeh.so.0, the problems and the docs;
#   3. dpkg-deb -x into a directory: the unpacked eeh finds its problems
#      there by name (next to the binary) and lists them all.
# Skipped (77) without cpack or dpkg-deb.
set -euo pipefail
build=$1 src=$2
command -v dpkg-deb >/dev/null && command -v cpack >/dev/null || { echo "deb_test: no cpack/dpkg-deb, skipped"; exit 77; }
tmp=$(mktemp -d "${TMPDIR:-/tmp}/eeh-deb-test.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
fail() { echo "deb_test: FAIL: $*" >&2; exit 1; }

(cd "$build" && cpack --config "$build/CPackConfig.cmake" -G DEB -B "$tmp/pkg") >"$tmp/cpack.log" 2>&1 ||
  { cat "$tmp/cpack.log"; fail "cpack -G DEB"; }
debs=("$tmp"/pkg/eeh_*.deb)
[ ${#debs[@]} -eq 1 ] && [ -f "${debs[0]}" ] || fail "cpack made no single eeh_*.deb: $(ls "$tmp/pkg")"
deb=${debs[0]}
version=$("$build/eeh" --version | head -n 1 | cut -d' ' -f2)
[ "$(dpkg-deb -f "$deb" Package)" = eeh ] || fail "Package is not eeh"
[ "$(dpkg-deb -f "$deb" Version)" = "$version" ] || fail "Version $(dpkg-deb -f "$deb" Version), eeh --version $version"
depends=$(dpkg-deb -f "$deb" Depends)
for d in libsundials-cvode6 libnlopt0 libinih1 libjansson4 liblapack3 libc6 python3; do
  [[ ", $depends," == *", $d "* || ", $depends," == *", $d,"* ]] || fail "Depends lacks $d: $depends"
done
echo "deb_test: $(basename "$deb"): Depends: $depends"

dpkg-deb -c "$deb" | awk '{print $6}' >"$tmp/contents"
for f in ./usr/bin/eeh ./usr/share/man/man1/eeh.1 ./usr/share/bash-completion/completions/eeh ./usr/include/eeh/api.h \
         ./usr/include/eeh/version.h ./usr/share/eeh/problems/fig10b_ei_peak.ini ./usr/share/doc/eeh/README.md \
         ./usr/share/doc/eeh/docs/python.md; do
  grep -qxF "$f" "$tmp/contents" || fail "$f not in the package"
done
for re in '/libeeh\.so\.0$' '/libeeh\.a$' '/pkgconfig/eeh\.pc$' '/cmake/eeh/eehConfig\.cmake$' \
          '^\./usr/lib/python3[.0-9]*/dist-packages/eeh/__init__\.py$'; do
  grep -qE "$re" "$tmp/contents" || fail "no file matching $re in the package"
done
[ "$(grep -c '^\./usr/share/eeh/problems/.*\.ini$' "$tmp/contents")" -eq "$(find "$src/problems" -name "*.ini" | wc -l)" ] ||
  fail "the package does not carry every problem"

dpkg-deb -x "$deb" "$tmp/root"
lp=$(find "$tmp/root" -name _libpath.py -path '*/eeh/*' | head -n 1)
grep -q "^LIBRARY = '/usr/lib[^']*/libeeh\.so\.0'$" "$lp" || fail "the module's _libpath.py does not name /usr/lib/.../libeeh.so.0: $(cat "$lp")"
(cd "$tmp" && env -u EEH_PROBLEM_PATH "$tmp/root/usr/bin/eeh" problems --paths >"$tmp/problems") || fail "unpacked eeh problems"
grep -qx "fig10b_ei_peak  *$tmp/root/usr/share/eeh/problems/fig10b_ei_peak.ini" "$tmp/problems" ||
  { cat "$tmp/problems"; fail "the unpacked eeh does not find its problems"; }
echo "deb_test: $(wc -l <"$tmp/contents") entries; command, man page, completion, libraries, headers, pkg-config, CMake package, Python module, $(grep -c '^\./usr/share/eeh/problems/.*\.ini$' "$tmp/contents") problems, docs"

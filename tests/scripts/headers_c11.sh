#!/usr/bin/env bash
# headers_c11.sh EEH SOURCE_DIR TMP: every public header (include/eeh/*.h, and
# the generated eeh/version.h) compiles on its own as strict ISO C11
# (-std=c11 -pedantic -Werror, no feature-test macros): a C caller of
# `#include <eeh/eeh.h>` needs no POSIX or GNU mode (issue 21: eeh/io.h once
# needed sigset_t, so `cc -std=c11 $(pkg-config --cflags --libs eeh)` failed).
set -euo pipefail
eeh=$1 src=$2 tmp=$3
build=$(dirname "$eeh")
cc=${CC:-cc}
command -v "$cc" >/dev/null || { echo "headers_c11: no C compiler"; exit 77; }
mkdir -p "$tmp"
n=0
for h in "$src"/include/eeh/*.h; do
  name=$(basename "$h")
  printf '#include <eeh/%s>\nint main(void) { return 0; }\n' "$name" > "$tmp/use_$name.c"
  if ! "$cc" -std=c11 -pedantic -Wall -Wextra -Werror -fsyntax-only -I "$src/include" -I "$build/include" \
       "$tmp/use_$name.c" 2> "$tmp/err_$name.txt"; then
    echo "headers_c11: eeh/$name does not compile as strict C11:" >&2
    cat "$tmp/err_$name.txt" >&2
    exit 1
  fi
  n=$((n + 1))
done
[ "$n" -gt 10 ] || { echo "headers_c11: only $n headers found in $src/include/eeh" >&2; exit 1; }
echo "headers_c11: $n public headers compile alone under -std=c11 -pedantic -Werror"

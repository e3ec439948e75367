#!/usr/bin/env bash
# exports.sh LIBEEH_SO VERSION_SCRIPT [DOC [UTIL_H]]: libeeh.so exports
# exactly the functions the public headers declare (the list
# cmake/EehExports.cmake wrote into VERSION_SCRIPT): each one is defined (no
# declaration without a definition), and no other function is exported
# (internal helpers stay hidden). With DOC (docs/library.md): the count it
# states, "(N public functions", is the true one. With UTIL_H
# (src/util/util.h, the non-domain helpers): none of the functions it
# declares is in the public list or exported.
set -euo pipefail
so=$1 map=$2 doc=${3:-} util=${4:-}
declared=$(grep -o 'eeh_[A-Za-z0-9_]*' "$map" | sort -u)
exported=$(nm -D --defined-only "$so" | awk '$2 == "T" || $2 == "W" || $2 == "D" || $2 == "B" || $2 == "R" {print $3}' | sort -u)
# One pair of lifecycle verbs (docs/library.md, "Lifecycle"): eeh_X_create /
# eeh_X_destroy; no other lifecycle verb ends a public name but these four.
verbs=$(echo "$declared" | grep -E '_(init|free|open|close|load|new|delete|release|alloc)$' |
        grep -vxE 'eeh_free|eeh_study_load|eeh_commit_open' || true)
[ -z "$verbs" ] || { echo "exports: lifecycle verbs other than create/destroy (docs/library.md, Lifecycle):" $verbs >&2; exit 1; }
missing=$(comm -23 <(echo "$declared") <(echo "$exported"))
extra=$(comm -13 <(echo "$declared") <(echo "$exported") | grep -v '^_\(init\|fini\)$' || true)
[ -z "$missing" ] || { echo "exports: declared in include/eeh/ but not defined in libeeh.so:" $missing >&2; exit 1; }
[ -z "$extra" ] || { echo "exports: exported but not in the public headers:" $extra >&2; exit 1; }
echo "exports: $(echo "$declared" | wc -l) public functions, all defined, nothing else exported"
if [ -n "$doc" ]; then
  n=$(echo "$declared" | wc -l)
  stated=$(grep -o '([0-9]* public functions' "$doc" | head -n 1 | tr -dc '0-9')
  [ "$stated" = "$n" ] || { echo "exports: $doc says ${stated:-no count of} public functions; libeeh.so exports $n" >&2; exit 1; }
fi
if [ -n "$util" ]; then
  helpers=$(grep -o 'eeh_[A-Za-z0-9_]*(' "$util" | tr -d '(' | sort -u)
  [ -n "$helpers" ] || { echo "exports: $util declares no eeh_ function" >&2; exit 1; }
  public=$(comm -12 <(echo "$helpers") <(sort -u <(echo "$declared") <(echo "$exported")))
  [ -z "$public" ] || { echo "exports: internal helpers of $util are public:" $public >&2; exit 1; }
  echo "exports: $(echo "$helpers" | wc -l) helpers of $util, none exported"
fi

#!/usr/bin/env bash
# check_exported_symbols.sh LIBRARY EXPECTED: the symbols LIBRARY (libvoxshell_runtime.a or .so) makes visible
# to a program that links it are exactly the names in EXPECTED (one a line, sorted). For a static archive:
# the global, default-visibility symbols its objects define (weak ones, the standard library's inline
# instances, excluded); for a shared library: its dynamic symbol table.
set -euo pipefail
lib=$1
expected=$2
if [[ $lib == *.a ]]; then
  actual=$(readelf -sW "$lib" | awk '$5 == "GLOBAL" && $6 == "DEFAULT" && $7 != "UND" && ($4 == "FUNC" || $4 == "OBJECT") {print $8}' | sort -u)
else
  actual=$(nm -D --defined-only "$lib" | awk '$2 ~ /^[TDRB]$/ {print $3}' | sort -u)
fi
if ! diff <(echo "$actual") <(grep -v '^#' "$expected" | sort -u) >/tmp/exported_symbols.diff.$$; then
  echo "check_exported_symbols: $lib exports other symbols than $expected (< exported, > listed):" >&2
  cat /tmp/exported_symbols.diff.$$ >&2
  rm -f /tmp/exported_symbols.diff.$$
  exit 1
fi
rm -f /tmp/exported_symbols.diff.$$
echo "check_exported_symbols: $lib exports the $(echo "$actual" | wc -l) functions of the API"

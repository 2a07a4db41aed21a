#!/usr/bin/env bash
# scripts/lint.sh DIR... - static analysis of the firmware cores.
#   1. cppcheck (warning, style, performance, portability) - findings fail the lint;
#   2. cppcheck's MISRA C:2012 addon: every finding must be covered by a deviation record of
#      docs/misra/deviations.md (scripts/misra_check.py cross-checks; an uncovered finding or a
#      record that covers nothing fails the lint). Rule texts are licensed separately: numbers only;
#   3. the strict warning set, compiled as C11 in both the double and the float build:
#      -Wall -Wextra -Werror -Wconversion -Wshadow -Wdouble-promotion -pedantic (and more).
set -uo pipefail
dirs=("$@")
[[ ${#dirs[@]} -gt 0 ]] || { echo "usage: scripts/lint.sh DIR..." >&2; exit 2; }
srcs=$(find "${dirs[@]}" -maxdepth 1 -name '*.c' 2>/dev/null | sort)
incs=$(for d in firmware/*/; do printf -- '-I%s ' "${d%/}"; done)
status=0

echo "lint: cppcheck $(cppcheck --version | awk '{print $2}') over ${dirs[*]}"
if ! cppcheck --quiet --std=c11 --enable=warning,style,performance,portability \
      --inline-suppr --error-exitcode=1 --suppress=missingIncludeSystem \
      --suppress=unusedFunction $incs $srcs; then
  echo "lint: cppcheck reported findings"; status=1
fi

misra_dump=$(mktemp -d)
if cppcheck --quiet --std=c11 --addon=misra --suppress=missingIncludeSystem \
     --cppcheck-build-dir="$misra_dump" $incs $srcs 2>"$misra_dump/misra.txt" >/dev/null; then
  n=$(grep -c 'misra-c2012' "$misra_dump/misra.txt" || true)
  echo "lint: MISRA C:2012 addon: $n findings, by rule:"
  grep -oE 'misra-c2012-[0-9.]+' "$misra_dump/misra.txt" | sort | uniq -c | sort -rn | sed 's/^/  /'
  # every finding must be covered by a deviation record (docs/misra/deviations.md)
  if ! python3 scripts/misra_check.py "$misra_dump/misra.txt" docs/misra/deviations.md; then
    echo "lint: MISRA findings not covered by a deviation record (fix them, or record a deviation)"; status=1
  fi
else
  echo "lint: the MISRA addon did not run"; status=1
fi
rm -rf "$misra_dump"
find "${dirs[@]}" -maxdepth 1 -name '*.dump' -delete 2>/dev/null
find "${dirs[@]}" -maxdepth 1 -name '*.ctu-info' -delete 2>/dev/null

WARN="-std=c11 -Wall -Wextra -Werror -Wconversion -Wsign-conversion -Wshadow -Wdouble-promotion \
-pedantic -Wstrict-prototypes -Wmissing-prototypes -Wvla -Wcast-qual -Wundef -Wredundant-decls \
-Wnull-dereference -Wformat=2 -Wswitch-enum -fsyntax-only"
for variant in "" "-DFW_REAL_FLOAT"; do
  for f in $srcs; do
    if ! ${CC:-cc} $WARN $variant $incs "$f"; then status=1; fi
  done
done
[[ $status -eq 0 ]] && echo "lint: strict warning set clean (double and float builds)"
[[ $status -eq 0 ]] && echo "lint: OK" || echo "lint: FAILED"
exit $status

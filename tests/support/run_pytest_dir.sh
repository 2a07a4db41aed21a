#!/usr/bin/env bash
# tests/support/run_pytest_dir.sh DIR LABEL [PYTEST_ARGS...] - pytest on the test directory DIR
# in the project's venv ($VENV_PY, set by mk/python.mk, else $FW_BUILD/venv/bin/python, else
# build/venv), with the repository on PYTHONPATH, byte code in the build tree, no .pytest_cache.
# Ends with one line "LABEL: N passed, N failed" (errors and a pytest that could not run count as
# failures) and exits non-zero on any failure. The per-directory run_pytest.sh scripts call it.
set -uo pipefail
dir=$(cd "$1" && pwd); label=$2; shift 2
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${FW_BUILD:-build}
[[ $build == /* ]] || build="$root/$build"
py=${VENV_PY:-$build/venv/bin/python}
[[ $py == /* || ! -e $py ]] || py="$(cd "$(dirname "$py")" && pwd)/$(basename "$py")"
if [[ ! -x $py ]]; then
  echo "run_pytest_dir.sh: no Python interpreter at $py (make $build/venv/.stamp)"
  echo "$label: 0 passed, 1 failed"
  exit 1
fi
log=$(mktemp)
trap 'rm -f "$log"' EXIT
cd "$root"
FW_BUILD="$build" PYTHONPATH="$root" PYTHONPYCACHEPREFIX="$build/pycache" MPLBACKEND=Agg \
  "$py" -m pytest -p no:cacheprovider -q -rfE "$dir" "$@" 2>&1 | tee "$log"
rc=${PIPESTATUS[0]}
summary=$(grep -E '^=*.*[0-9]+ (passed|failed|error)' "$log" | tail -n 1)
count() { echo "$summary" | grep -oE "[0-9]+ $1" | grep -oE '^[0-9]+' || echo 0; }
passed=$(count passed)
failed=$(( $(count failed) + $(count 'errors?') ))
if [[ $rc -ne 0 && $failed -eq 0 ]]; then
  failed=1
  echo "run_pytest_dir.sh: pytest exited with status $rc"
fi
echo "$label: $passed passed, $failed failed"
[[ $rc -eq 0 && $failed -eq 0 ]]

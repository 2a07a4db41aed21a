#!/usr/bin/env bash
# tests/calibrate/run_pytest.sh [PYTEST_ARGS...] - the calibration's tests (pytest on
# tests/calibrate in the project's venv: $VENV_PY, else $FW_BUILD/venv/bin/python).
# Last line "pytest-calibrate: N passed, N failed"; non-zero exit on any failure.
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=${FW_BUILD:-build}
[[ $build == /* ]] || build="$root/$build"
py=${VENV_PY:-$build/venv/bin/python}
[[ $py == /* || ! -e $py ]] || py="$root/$py"
if [[ ! -x $py ]]; then
  echo "run_pytest.sh: no Python interpreter at $py"
  echo "pytest-calibrate: 0 passed, 1 failed"
  exit 1
fi
cd "$root"
out=$(mktemp)
trap 'rm -f "$out"' EXIT
FW_BUILD="$build" PYTHONPATH="$root" PYTHONPYCACHEPREFIX="$build/pycache" MPLBACKEND=Agg \
  "$py" -m pytest -p no:cacheprovider -q -rfE "$here" "$@" 2>&1 | tee "$out"
rc=${PIPESTATUS[0]}
last=$(grep -E '[0-9]+ (passed|failed|error)' "$out" | tail -n 1)
n() { echo "$last" | grep -oE "[0-9]+ $1" | grep -oE '^[0-9]+' || echo 0; }
passed=$(n passed)
failed=$(( $(n failed) + $(n 'errors?') ))
(( rc != 0 && failed == 0 )) && failed=1
echo "pytest-calibrate: $passed passed, $failed failed"
(( rc == 0 && failed == 0 ))

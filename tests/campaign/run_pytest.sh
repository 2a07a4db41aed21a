#!/usr/bin/env bash
# tests/campaign/run_pytest.sh [PYTEST_ARGS...] - the safety campaign's tests (pytest on
# tests/campaign with the project's venv: $VENV_PY, else $FW_BUILD/venv/bin/python).
# Ends with "pytest-campaign: N passed, N failed"; exits non-zero on any failure.
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=${FW_BUILD:-build}
[[ $build == /* ]] || build="$root/$build"
py=${VENV_PY:-$build/venv/bin/python}
[[ $py == /* || ! -e $py ]] || py="$root/$py"
if [[ ! -x $py ]]; then
  echo "run_pytest.sh: no Python interpreter at $py"
  echo "pytest-campaign: 0 passed, 1 failed"
  exit 1
fi
log=$(mktemp)
trap 'rm -f "$log"' EXIT
cd "$root"
FW_BUILD="$build" PYTHONPYCACHEPREFIX="$build/pycache" MPLBACKEND=Agg \
  "$py" -m pytest -p no:cacheprovider -q -rfE "$here" "$@" 2>&1 | tee "$log"
rc=${PIPESTATUS[0]}
summary=$(grep -E '^=*.*[0-9]+ (passed|failed|error)' "$log" | tail -n 1)
count() { echo "$summary" | grep -oE "[0-9]+ $1" | grep -oE '^[0-9]+' || echo 0; }
passed=$(count passed)
failed=$(( $(count failed) + $(count errors?) ))
if [[ $rc -ne 0 && $failed -eq 0 ]]; then
  failed=1
  echo "run_pytest.sh: pytest exited with status $rc"
fi
echo "pytest-campaign: $passed passed, $failed failed"
[[ $rc -eq 0 && $failed -eq 0 ]]

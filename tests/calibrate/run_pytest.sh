#!/usr/bin/env bash
# tests/calibrate/run_pytest.sh [PYTEST_ARGS...] - the calibrate tests: pytest on tests/calibrate through
# tests/support/run_pytest_dir.sh; last line "pytest-calibrate: N passed, N failed".
here=$(cd "$(dirname "$0")" && pwd)
exec "$here/../support/run_pytest_dir.sh" "$here" pytest-calibrate "$@"

#!/usr/bin/env bash
# tests/campaign/run_pytest.sh [PYTEST_ARGS...] - the campaign tests: pytest on tests/campaign through
# tests/support/run_pytest_dir.sh; last line "pytest-campaign: N passed, N failed".
here=$(cd "$(dirname "$0")" && pwd)
exec "$here/../support/run_pytest_dir.sh" "$here" pytest-campaign "$@"

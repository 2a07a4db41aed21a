#!/usr/bin/env bash
# fuzz/run_regressions.sh - part of make test (mk/fuzz.mk): every input ever kept for a fuzz
# target (fuzz/regressions/<target>/: the crashes and timeouts found, minimised where libFuzzer
# could) and its seed corpus (fuzz/corpus/<target>/) replayed once through the harness built
# without the fuzzer's main ($FUZZ_DIR/bin/<target>-replay, ASan + UBSan, the harness's
# invariants), and the Python importers' inputs through fuzz/py/fuzz_traces.py --replay.
# One test per input file; closing line "N passed, N failed".
set -uo pipefail
cd "$(dirname "$0")/.."
FUZZ_DIR=${FUZZ_DIR:-build/fuzz}
VENV_PY=${VENV_PY:-build/venv/bin/python}
C_TARGETS="scenario trace_csv cell_json fwcli fwh_raw fwh_struct replay_log tick"
PY_TARGETS="py_bvh py_kinect2 py_k4abt"
passed=0 failed=0
count_files() { find "$@" -type f 2>/dev/null | wc -l; }
run_target() { # target command...
  local t=$1; shift
  local dirs=() d
  for d in "fuzz/regressions/$t" "fuzz/corpus/$t"; do [[ -d $d ]] && dirs+=("$d"); done
  local n; n=$(count_files "${dirs[@]}")
  local log="$FUZZ_DIR/logs/replay-$t.log"
  mkdir -p "$FUZZ_DIR/logs"
  if "$@" "${dirs[@]}" >"$log" 2>&1; then
    echo "fuzz regressions $t: $n inputs, all pass"
    passed=$((passed + n))
  else
    # name the failing inputs: replay them one by one
    local f bad=0
    while IFS= read -r f; do
      if ! "$@" "$f" >/dev/null 2>&1; then echo "fuzz regressions $t: FAILED on $f"; bad=$((bad + 1)); fi
    done < <(find "${dirs[@]}" -type f | sort)
    [[ $bad -eq 0 ]] && bad=1
    tail -n 30 "$log"
    failed=$((failed + bad)); passed=$((passed + n - bad))
  fi
}
for t in $C_TARGETS; do
  if [[ ! -x $FUZZ_DIR/bin/$t-replay ]]; then
    echo "fuzz regressions $t: $FUZZ_DIR/bin/$t-replay not built"; failed=$((failed + 1)); continue
  fi
  run_target "$t" "$FUZZ_DIR/bin/$t-replay"
done
for t in $PY_TARGETS; do
  run_target "$t" env PYTHONPATH=tools "$VENV_PY" fuzz/py/fuzz_traces.py "${t#py_}" --replay
done
echo "fuzz regressions: $passed passed, $failed failed"
[[ $failed -eq 0 ]]

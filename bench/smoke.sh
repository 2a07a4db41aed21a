#!/usr/bin/env bash
# bench/smoke.sh - make test's check of the make bench drivers (mk/bench.mk adds it to
# EXTRA_TEST_SCRIPTS; about a second): the S4 episodes run, the stages timed alone reproduce the
# tick's own outputs, the replay is bit-identical, an adversarial episode runs without a fault,
# the firmware and Eigen reference agree to 1e-9, and so do the firmware's and FCL's capsule
# distances. Prints "bench-smoke: N passed, N failed"; exit status non-zero on a failure.
set -uo pipefail
cd "$(dirname "$0")/.."
BUILD=${FW_BUILD:-build}
pass=0; fail=0
for cmd in "$BUILD/bench/bench_tick smoke" "$BUILD/bench/bench_eigen smoke" "$BUILD/bench/bench_query smoke"; do
  out=$($cmd 2>&1); rc=$?
  echo "$out" | grep -v -E '^bench-(eigen-|query-)?smoke:'
  p=$(echo "$out" | sed -n 's/.*: \([0-9]*\) passed, \([0-9]*\) failed$/\1/p' | tail -n 1)
  f=$(echo "$out" | sed -n 's/.*: \([0-9]*\) passed, \([0-9]*\) failed$/\2/p' | tail -n 1)
  if [[ -z "$p" ]]; then p=0; f=1; echo "FAIL $cmd: no summary line (exit status $rc)"; fi
  if [[ $rc -ne 0 && "$f" == "0" ]]; then f=1; echo "FAIL $cmd: exit status $rc"; fi
  pass=$((pass + p)); fail=$((fail + f))
done
echo "bench-smoke: $pass passed, $fail failed"
[[ $fail -eq 0 ]]

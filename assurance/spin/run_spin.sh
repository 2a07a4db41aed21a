#!/usr/bin/env bash
# assurance/spin/run_spin.sh OUT_DIR - model-check the supervisor's transition function (issue 17
# item 4; docs/requirements.md REQ-VER-002).
#
# For each set of timer thresholds (the defaults of supervisor.pml, and all of them 1 tick, the
# edge where "at least T" and "more than T" differ most), spin generates the verifier of
# assurance/spin/supervisor.pml and checks:
#   - every safety property (p_*) holds: pan -a (acceptance cycles, so p_live is a liveness check)
#     reports "errors: 0" over the full state space;
#   - no deadlock: the model without its claims (-DNOCLAIM) has no invalid end state;
#   - every mode is reachable: each reach_<mode> claim ("never <mode>") must FAIL;
#   - the checks can fail: the BROKEN_RELEASE model (releases one tick early) must violate
#     p_release and the BROKEN_STOP model (stops only inside the caution band) must violate p_stop.
# It also checks that tests/safety/sup_model_gen.h (the model's step in C, committed, run by
# tests/safety/test_sup_conformance.c against the firmware) is what pml2c.py makes of the model.
# Writes OUT_DIR/spin.txt (one line per check) and ends with one line:
#   spin: N properties x M threshold sets proved, K reachability/mutant checks failed as expected, 0 unexpected
# Exit 1 on any unexpected result.
set -uo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
OUT=${1:-$ROOT/build/verify}
mkdir -p "$OUT"
OUT=$(cd "$OUT" && pwd)
REPORT=$OUT/spin.txt
: >"$REPORT"
PY=${PYTHON3:-python3}
MAXDEPTH=200000
bad=0
proved=0
expected_fail=0

note() { echo "$*" | tee -a "$REPORT"; }

# The generated header must be current (one source: the model).
if ! "$PY" "$ROOT/assurance/spin/pml2c.py" "$ROOT/assurance/spin/supervisor.pml" |
    cmp -s - "$ROOT/tests/safety/sup_model_gen.h"; then
  note "FAIL tests/safety/sup_model_gen.h is stale: python3 assurance/spin/pml2c.py assurance/spin/supervisor.pml > tests/safety/sup_model_gen.h"
  bad=$((bad + 1))
else
  note "ok   tests/safety/sup_model_gen.h matches assurance/spin/supervisor.pml"
fi

PROPS=$(grep -oE '^ltl p_[a-z_]+' "$ROOT/assurance/spin/supervisor.pml" | awk '{print $2}')
REACH=$(grep -oE '^ltl reach_[a-z_]+' "$ROOT/assurance/spin/supervisor.pml" | awk '{print $2}')

# build DIR DEFINES...: spin -a the model in DIR with the defines, compile pan (and pan_noclaim)
build() {
  local dir=$1; shift
  mkdir -p "$dir"
  "$PY" "$ROOT/assurance/spin/gen_enums.py" "$ROOT/firmware/safety/safety.h" >"$dir/sup_enums.pml" || return 1
  cp "$ROOT/assurance/spin/supervisor.pml" "$dir/"
  (cd "$dir" && spin "$@" -a supervisor.pml >spin_gen.log 2>&1 &&
     cc -O2 -w -o pan pan.c && cc -O2 -w -DNOCLAIM -o pan_noclaim pan.c) || return 1
}

# run DIR CLAIM: "errors: N" of pan -a on that claim
errors_of() {
  (cd "$1" && ./pan -a -m$MAXDEPTH -N "$2" >"run_$2.log" 2>&1; grep -oE 'errors: [0-9]+' "run_$2.log" | awk '{print $2}')
}

SETS=("default:" "all_one:-DT_REL=1 -DT_CAU=1 -DT_REC=1 -DT_FC=1")
for set in "${SETS[@]}"; do
  name=${set%%:*}; defs=${set#*:}
  dir=$OUT/spin_$name
  # shellcheck disable=SC2086
  if ! build "$dir" $defs; then
    note "FAIL [$name] spin/cc could not build the verifier (see $dir/spin_gen.log)"
    bad=$((bad + 1)); continue
  fi
  for p in $PROPS; do
    e=$(errors_of "$dir" "$p")
    st=$(grep -oE '^ *[0-9]+ states, stored' "$dir/run_$p.log" | awk '{print $1}')
    if [[ "$e" == "0" ]]; then
      note "ok   [$name] $p holds ($st states)"; proved=$((proved + 1))
    else
      note "FAIL [$name] $p: errors ${e:-?} (trail: $dir/supervisor.pml.trail, spin -t -p)"; bad=$((bad + 1))
    fi
  done
  (cd "$dir" && ./pan_noclaim -m$MAXDEPTH >run_deadlock.log 2>&1)
  if grep -q 'errors: 0' "$dir/run_deadlock.log"; then
    note "ok   [$name] no deadlock (no invalid end state)"; proved=$((proved + 1))
  else
    note "FAIL [$name] deadlock or assertion: see $dir/run_deadlock.log"; bad=$((bad + 1))
  fi
  for r in $REACH; do
    e=$(errors_of "$dir" "$r")
    if [[ "${e:-0}" != "0" ]]; then
      note "ok   [$name] ${r#reach_} is reachable ($r fails as it must)"; expected_fail=$((expected_fail + 1))
    else
      note "FAIL [$name] ${r#reach_} is unreachable"; bad=$((bad + 1))
    fi
  done
  rm -f "$dir"/*.trail
done

# The checks can fail: deliberately wrong models.
for mut in BROKEN_RELEASE:p_release BROKEN_STOP:p_stop; do
  def=${mut%%:*}; prop=${mut#*:}
  dir=$OUT/spin_$def
  if ! build "$dir" "-D$def"; then
    note "FAIL [$def] could not build"; bad=$((bad + 1)); continue
  fi
  e=$(errors_of "$dir" "$prop")
  if [[ "${e:-0}" != "0" ]]; then
    note "ok   [$def] $prop is violated by the broken model, as it must be"; expected_fail=$((expected_fail + 1))
  else
    note "FAIL [$def] $prop holds on a broken model: the property is too weak"; bad=$((bad + 1))
  fi
done

nprops=$(echo "$PROPS" | wc -w)
echo "spin: $((nprops + 1)) properties (incl. no deadlock) x ${#SETS[@]} threshold sets: $proved proved; $expected_fail reachability/mutant checks failed as expected; $bad unexpected" | tee -a "$REPORT"
[[ $bad -eq 0 ]]

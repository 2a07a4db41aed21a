#!/usr/bin/env bash
# assurance/eva/run_eva.sh OUT_DIR - Frama-C EVA (runtime-error freedom) over the supervisor and
# the safety tick (issue 17 item 5; docs/eva.md; REQ-VER-003).
#
#   supervisor  safety_sup_step from every state and input (assurance/eva/eva_sup_main.c), with a
#               configuration make accepted (eva_sup_valid_cfg) and one from anywhere
#               (eva_sup_any_cfg); every alarm must be listed, with its reason, in docs/eva.md's
#               table "Justified alarms" (file:line and the alarm's kind): an unlisted alarm fails
#   tick        safety_step, the whole safety chain, from safety_init over two ticks under the
#               input ranges of assurance/eva/eva_tick_main.c: the alarm count may not exceed
#               the baseline of assurance/eva/tick_alarms_baseline.txt (a ratchet: the alarms
#               are not all triaged yet, docs/eva.md says which kinds)
# Writes OUT_DIR/eva_<entry>.log and OUT_DIR/eva.txt; ends with one line
#   eva: supervisor N alarms (N justified, 0 unjustified); tick N alarms (baseline B)
set -uo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
OUT=${1:-$ROOT/build/verify}
mkdir -p "$OUT"
cd "$ROOT"
INC="-Ifirmware/core -Ifirmware/safety -Ifirmware/kin -Ifirmware/ik -Ifirmware/traj"
FC=(frama-c -c11 -machdep x86_64 -cpp-extra-args="$INC")
SUP_SRCS="assurance/eva/eva_sup_main.c firmware/safety/safety_supervisor.c firmware/safety/safety_sup_cfg.c firmware/safety/safety_names.c firmware/core/fw_real.c firmware/core/fw_fault.c"
TICK_SRCS="assurance/eva/eva_tick_main.c $(ls firmware/safety/*.c firmware/core/*.c firmware/kin/*.c | tr '\n' ' ')"
TICK_PRECISION=${EVA_TICK_PRECISION:-1}
bad=0

# alarms LOG: "file:line kind" of every alarm EVA reported
alarms() {
  awk '/^\[eva:alarm\]/ { loc = $2; sub(/:$/, "", loc); getline; k = $0; sub(/^ +/, "", k); sub(/\..*/, "", k);
       print loc " " k }' "$1" | sort -u
}

run() { # ENTRY SRCS PRECISION
  # shellcheck disable=SC2086
  "${FC[@]}" $2 -main "$1" -eva -eva-precision "$3" >"$OUT/eva_$1.log" 2>&1
  if ! grep -q 'ANALYSIS SUMMARY' "$OUT/eva_$1.log"; then
    echo "eva: FAIL $1: frama-c did not complete (see $OUT/eva_$1.log)"; return 1
  fi
}

: >"$OUT/eva.txt"
sup_n=0; sup_j=0
for entry in eva_sup_valid_cfg eva_sup_any_cfg; do
  run "$entry" "$SUP_SRCS" 3 || { bad=$((bad + 1)); continue; }
  while read -r loc kind; do
    [[ -z "$loc" ]] && continue
    sup_n=$((sup_n + 1))
    if grep -qF "| $loc | $kind |" docs/eva.md; then
      sup_j=$((sup_j + 1)); echo "ok   [$entry] $loc $kind: justified in docs/eva.md" | tee -a "$OUT/eva.txt"
    else
      bad=$((bad + 1)); echo "FAIL [$entry] $loc $kind: not justified in docs/eva.md" | tee -a "$OUT/eva.txt"
    fi
  done < <(alarms "$OUT/eva_$entry.log")
done

base=$(grep -oE '^[0-9]+' assurance/eva/tick_alarms_baseline.txt | head -n 1)
tick_n=-1
if run eva_tick "$TICK_SRCS" "$TICK_PRECISION"; then
  tick_n=$(grep -oE '^ +[0-9]+ alarms? generated' "$OUT/eva_eva_tick.log" | grep -oE '[0-9]+' || echo 0)
  grep -A6 'alarms\? generated' "$OUT/eva_eva_tick.log" | sed -n '2,6p' | grep -E '^ +[0-9]+ ' | tee -a "$OUT/eva.txt"
  if (( tick_n > base )); then
    bad=$((bad + 1)); echo "FAIL [eva_tick] $tick_n alarms, above the baseline $base (assurance/eva/tick_alarms_baseline.txt)" | tee -a "$OUT/eva.txt"
  fi
else
  bad=$((bad + 1))
fi
echo "eva: supervisor $sup_n alarms ($sup_j justified, $((sup_n - sup_j)) unjustified); tick $tick_n alarms (baseline $base); $bad failure(s)" | tee -a "$OUT/eva.txt"
[[ $bad -eq 0 ]]

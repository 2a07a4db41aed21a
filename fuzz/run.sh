#!/usr/bin/env bash
# fuzz/run.sh SECONDS TARGET... - run each fuzz target for SECONDS (or FUZZ_RUNS executions,
# whichever comes first), one after the other, one process each (a single in-process run, the
# same as -jobs=1 -workers=1 without its fork and log files: the machine
# is shared). Called by `make fuzz` (mk/fuzz.mk), which builds the binaries first.
#
# Binaries in $FUZZ_DIR/bin/. Per target, under $FUZZ_WORK (default $FUZZ_DIR; make fuzz-long:
# $FUZZ_DIR/long): the working corpus corpus/<t>/ (new inputs land there) seeded by
# fuzz/corpus/<t>/, crashes in artifacts/<t>/, the log logs/<t>.log and one summary line in
# summary.txt: executions, corpus size, cov and ft (libFuzzer's final
# coverage counters), seconds, crashes. Exits non-zero if any target crashed, timed out, ran out
# of memory or printed a sanitizer report.
set -uo pipefail
cd "$(dirname "$0")/.."
secs=${1:?usage: fuzz/run.sh SECONDS TARGET...}
shift
FUZZ_DIR=${FUZZ_DIR:-build/fuzz}
FUZZ_WORK=${FUZZ_WORK:-$FUZZ_DIR}
VENV_PY=${VENV_PY:-build/venv/bin/python}
mkdir -p "$FUZZ_WORK/logs"
summary="$FUZZ_WORK/summary.txt"
status=0
for t in "$@"; do
  work="$FUZZ_WORK/corpus/$t" art="$FUZZ_WORK/artifacts/$t/" log="$FUZZ_WORK/logs/$t.log"
  mkdir -p "$work" "$art" "fuzz/regressions/$t"
  # one in-process run (no -jobs: libFuzzer would fork workers and log to fuzz-N.log)
  args=(-max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1)
  [[ -n ${FUZZ_RUNS:-} ]] && args+=(-runs="$FUZZ_RUNS") # stop after that many executions (or SECONDS)
  args+=(-artifact_prefix="$art" "$work" "fuzz/corpus/$t")
  start=$(date +%s)
  case $t in
    py_*) PYTHONPATH=tools "$VENV_PY" fuzz/py/fuzz_traces.py "${t#py_}" "${args[@]}" >"$log" 2>&1 ;;
    *)    "$FUZZ_DIR/bin/$t" "${args[@]}" >"$log" 2>&1 ;;
  esac
  rc=$?
  took=$(( $(date +%s) - start ))
  execs=$(grep -oE 'stat::number_of_executed_units: [0-9]+' "$log" | tail -n 1 | awk '{print $2}')
  last=$(grep -E '^#[0-9]+' "$log" | tail -n 1)
  cov=$(echo "$last" | grep -oE 'cov: [0-9]+' | awk '{print $2}')
  ft=$(echo "$last" | grep -oE 'ft: [0-9]+' | awk '{print $2}')
  files=$(find "$work" -type f | wc -l)
  crashes=$(find "$art" -type f | wc -l)
  reports=$(grep -cE 'ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)|runtime error:|fuzz invariant broken' "$log")
  rate=$(grep -oE 'stat::average_exec_per_sec: +[0-9]+' "$log" | tail -n 1 | awk '{print $2}')
  timeouts=$(grep -c 'ERROR: libFuzzer: timeout' "$log")
  line="fuzz $t: execs ${execs:-?} exec/s ${rate:-?} corpus $files cov ${cov:-?} ft ${ft:-?} time ${took}s"
  line+=" crashes $crashes timeouts $timeouts reports $reports rc $rc ($(date -u +%FT%TZ), $(git rev-parse --short HEAD 2>/dev/null))"
  echo "$line" | tee -a "$summary"
  if [[ $rc -ne 0 || $crashes -ne 0 || $reports -ne 0 ]]; then
    status=1
    echo "fuzz $t: FAILED, see $log and $art (minimise with -minimize_crash=1, keep it in fuzz/regressions/$t/)"
  fi
done
exit $status

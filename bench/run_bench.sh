#!/usr/bin/env bash
# bench/run_bench.sh - make bench's recipe (mk/bench.mk builds the drivers first, then runs
# this). Runs every measurement into $BUILD/bench/*.txt and writes bench/results.md from them
# (bench/report.py). Nothing here is a pass/fail check: the targets are reported.
#
#   1. host tick:  bench_tick time $BENCH_TICKS        (full tick + stages, pinned to one CPU)
#      1b. the same with BENCH_ADV=1 (the adversarial set of issue 15), $BENCH_ADV_TICKS ticks
#   2. Eigen:      bench_eigen run $BENCH_EIGEN_CALLS  (firmware vs Eigen reference, same inputs)
#      2b. bench_query run: capsule distance against FCL, the query on S4-like / adversarial scenes
#   3. callgrind:  bench_tick callgrind E M under valgrind (one profile dump per measured tick)
#      3b. the same on the adversarial set
#   4. target:     the Cortex-M helper's instruction count under QEMU (and of fw-qemu-adv.elf)
#   5. hostsim:    the host-in-the-loop lockstep real-time factor (hostsim's bench entry, or
#                  hostsim --lockstep with fw_host as the commander: bench/hostsim_lockstep.sh)
# Environment (set by mk/bench.mk): BUILD MAKE BENCH_TICKS BENCH_CG_EPISODES BENCH_CG_MEASURE
# BENCH_OUT CC CXX FW_CFLAGS BENCH_CFLAGS BENCH_CXXFLAGS; optional BENCH_EIGEN_CALLS,
# BENCH_TARGET_TICKS, BENCH_SEED.
set -uo pipefail
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build}
MAKE=${MAKE:-make}
DIR="$BUILD/bench"
TICKS=${BENCH_TICKS:-1000000}
CG_E=${BENCH_CG_EPISODES:-20}
CG_M=${BENCH_CG_MEASURE:-60}
EIGEN_CALLS=${BENCH_EIGEN_CALLS:-200000}
TARGET_TICKS=${BENCH_TARGET_TICKS:-20}
ADV_TICKS=${BENCH_ADV_TICKS:-$(( TICKS / 5 ))}   # adversarial host ticks (default a fifth of TICKS)
CG_ADV_E=${BENCH_CG_ADV_EPISODES:-$(( (CG_E + 1) / 2 ))}
QUERY_REPS=${BENCH_QUERY_REPS:-200}
SEED=${BENCH_SEED:-1}
OUT=${BENCH_OUT:-bench/results.md}
mkdir -p "$DIR"
t_begin=$(date +%s)

kv() { printf '%s=%s\n' "$1" "$2"; }
first_line() { "$@" 2>&1 | head -n 1; }

# ---- machine and build information ---------------------------------------------------------
{
  kv date "$(date -u '+%Y-%m-%d %H:%M:%S UTC')"
  kv git_commit "$(git rev-parse HEAD 2>/dev/null || echo unknown)"
  kv git_subject "$(git log -1 --format=%s 2>/dev/null | cut -c1-100)"
  kv git_dirty_firmware "$(git status --porcelain -- firmware 2>/dev/null | wc -l)"
  kv git_dirty_bench "$(git status --porcelain -- bench mk/bench.mk 2>/dev/null | grep -v 'bench/results.md' | wc -l)"
  kv cpu_model "$(grep -m1 '^model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//')"
  kv cpu_mhz "$(grep -m1 '^cpu MHz' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//')"
  kv cpu_flags_avx2 "$(grep -m1 -o -w avx2 /proc/cpuinfo || echo no)"
  kv cpu_flags_fma "$(grep -m1 -o -w fma /proc/cpuinfo || echo no)"
  kv cores_online "$(nproc --all)"
  kv cores_usable "$(nproc)"
  kv threads_per_core "$(lscpu 2>/dev/null | sed -n 's/^Thread(s) per core: *//p')"
  kv hypervisor "$(lscpu 2>/dev/null | sed -n 's/^Hypervisor vendor: *//p')"
  kv kernel "$(uname -srm)"
  kv loadavg_start "$(cut -d' ' -f1-3 /proc/loadavg)"
  kv cc "$(first_line "${CC:-cc}" --version)"
  kv cxx "$(first_line "${CXX:-c++}" --version)"
  kv valgrind "$(first_line valgrind --version)"
  kv qemu "$(first_line qemu-system-arm --version)"
  kv arm_cc "$(first_line arm-none-eabi-gcc --version)"
  kv python "$(first_line python3 --version)"
  kv fw_cflags "${FW_CFLAGS:-}"
  kv bench_cflags "${BENCH_CFLAGS:-}"
  kv bench_cxxflags "${BENCH_CXXFLAGS:-}"
  kv bench_ticks "$TICKS"
  kv adv_ticks "$ADV_TICKS"
  kv cg_episodes "$CG_E"
  kv cg_adv_episodes "$CG_ADV_E"
} > "$DIR/machine.txt"

# ---- 1. host full tick and stages -----------------------------------------------------------
echo "== bench 1/5: host tick timing, $TICKS ticks (full tick, then the stages on the same inputs)"
if ! "$DIR/bench_tick" time "$TICKS" "$SEED" > "$DIR/time.txt" 2> "$DIR/time.err"; then
  echo "bench: bench_tick time failed:"; cat "$DIR/time.err"; exit 1
fi
grep -E '^(full|stage\.sum)\.median=' "$DIR/time.txt" | sed 's/^/   /'

# ---- 1b. the same on the adversarial set (issue 15): a person wrapped around the arm ----------
echo "== bench 1b: host tick timing on the adversarial set, $ADV_TICKS ticks (BENCH_ADV=1)"
if ! BENCH_ADV=1 "$DIR/bench_tick" time "$ADV_TICKS" "$SEED" > "$DIR/time_adv.txt" 2> "$DIR/time_adv.err"; then
  echo "bench: bench_tick time (adversarial) failed:"; cat "$DIR/time_adv.err"; exit 1
fi
grep -E '^(full|filtered)\.(median|p999)=' "$DIR/time_adv.txt" | sed 's/^/   /'

# ---- 2. firmware against the Eigen reference ------------------------------------------------
echo "== bench 2/5: firmware FK/J/SVD/DLS/null space against Eigen, $EIGEN_CALLS calls each"
if ! "$DIR/bench_eigen" run "$EIGEN_CALLS" "$SEED" > "$DIR/eigen.txt" 2> "$DIR/eigen.err"; then
  echo "bench: bench_eigen run failed:"; cat "$DIR/eigen.err"; exit 1
fi
grep -E 'ratio_median|max_abs_diff' "$DIR/eigen.txt" | sed 's/^/   /'

# ---- 2b. the capsule distance against FCL, the query on S4-like and adversarial scenes --------
echo "== bench 2b: capsule-capsule distance against FCL, the query alone"
if ! "$DIR/bench_query" run "$QUERY_REPS" "$SEED" > "$DIR/query.txt" 2> "$DIR/query.err"; then
  echo "bench: bench_query run failed:"; cat "$DIR/query.err"; exit 1
fi
grep -E '^pair_.*median|max_abs_diff' "$DIR/query.txt" | sed 's/^/   /'

# ---- 3. instruction counts per tick under callgrind -----------------------------------------
echo "== bench 3/5: callgrind, $CG_E episodes, ~$CG_M measured ticks each"
rm -f "$DIR/callgrind.out" "$DIR"/callgrind.out.*
if valgrind --tool=callgrind --callgrind-out-file="$DIR/callgrind.out" --collect-atstart=no \
     --toggle-collect=bench_tick_measured --dump-instr=no --combine-dumps=yes \
     "$DIR/bench_tick" callgrind "$CG_E" "$CG_M" "$SEED" > "$DIR/cg_ticks.txt" 2> "$DIR/cg.log"; then
  kv status ok > "$DIR/cg_status.txt"
else
  { kv status failed; kv reason "valgrind exit status $? ($(tail -n 1 "$DIR/cg.log"))"; } > "$DIR/cg_status.txt"
fi
python3 bench/cgparse.py "$DIR/callgrind.out" "$DIR/cg_ticks.txt" "$DIR/cg_parsed.json" || true
rm -f "$DIR/callgrind.out" # tens of MB; cg_parsed.json keeps what the report uses
echo "== bench 3b: callgrind on the adversarial set, $CG_ADV_E episodes"
if BENCH_ADV=1 valgrind --tool=callgrind --callgrind-out-file="$DIR/callgrind_adv.out" --collect-atstart=no \
     --toggle-collect=bench_tick_measured --dump-instr=no --combine-dumps=yes \
     "$DIR/bench_tick" callgrind "$CG_ADV_E" "$CG_M" "$SEED" > "$DIR/cg_adv_ticks.txt" 2> "$DIR/cg_adv.log"; then
  kv status ok > "$DIR/cg_adv_status.txt"
else
  { kv status failed; kv reason "valgrind exit status $? ($(tail -n 1 "$DIR/cg_adv.log"))"; } > "$DIR/cg_adv_status.txt"
fi
python3 bench/cgparse.py "$DIR/callgrind_adv.out" "$DIR/cg_adv_ticks.txt" "$DIR/cg_adv_parsed.json" || true
rm -f "$DIR/callgrind_adv.out"

# ---- 4. target instructions per tick under emulation ----------------------------------------
# The Cortex-M helper's entry points, in order of preference: a `target-insns` make target; or
# scripts/target_insn_count.py on $(BUILD)/target/fw-qemu.elf (mk/target.mk).
echo "== bench 4/5: target build instructions per tick under QEMU"
tgt="$DIR/target.txt"
: > "$tgt"; rm -f "$DIR/target_raw.txt" "$DIR/target_build.txt"
# What the measured tick body runs: fw_ctrl_tick is in the image only if the body calls it
# (--gc-sections drops everything unreferenced), so the symbol table decides.
tgt_body() {
  local elf="$BUILD/target/fw-qemu.elf" nm=${ARM_NM:-arm-none-eabi-nm}
  if [[ -f "$elf" ]]; then
    local syms; syms=$("$nm" "$elf" 2>/dev/null) # (not piped into grep -q: pipefail + SIGPIPE)
    if grep -qw fw_ctrl_tick <<< "$syms"; then kv body full_tick
    elif grep -qw kin_fk <<< "$syms"; then kv body fk_jacobian_only
    else kv body unknown; fi
  fi
}
if grep -qsE '^target-insns:' mk/*.mk; then
  if "$MAKE" --no-print-directory BUILD="$BUILD" TICKS="$TARGET_TICKS" target-insns > "$DIR/target_raw.txt" 2>&1; then
    kv status measured >> "$tgt"; kv method "make target-insns" >> "$tgt"
  else
    kv status failed >> "$tgt"; kv reason "make target-insns failed: $(tail -n 1 "$DIR/target_raw.txt")" >> "$tgt"
  fi
elif [[ -x scripts/target_insn_count.py ]] && grep -qs 'fw-qemu.elf' mk/target.mk; then
  elf="$BUILD/target/fw-qemu.elf"
  if ! "$MAKE" --no-print-directory BUILD="$BUILD" "$elf" > "$DIR/target_build.txt" 2>&1; then
    kv status failed >> "$tgt"
    kv reason "the target build ($elf) failed: $(grep -m1 -E 'error|Error' "$DIR/target_build.txt" | cut -c1-200)" >> "$tgt"
  elif scripts/target_insn_count.py "$elf" --ticks "$TARGET_TICKS" > "$DIR/target_raw.txt" 2>&1; then
    kv status measured >> "$tgt"
    kv method "scripts/target_insn_count.py $elf --ticks $TARGET_TICKS (QEMU mps2-an500, Cortex-M7)" >> "$tgt"
  else
    kv status failed >> "$tgt"; kv reason "scripts/target_insn_count.py failed: $(tail -n 1 "$DIR/target_raw.txt")" >> "$tgt"
  fi
else
  kv status not_measured >> "$tgt"
  kv reason "no target instruction-count entry (no target-insns make target, no scripts/target_insn_count.py)" >> "$tgt"
fi
tgt_body >> "$tgt"
if [[ -f "$DIR/target_raw.txt" ]]; then
  line=$(grep -E 'instructions per tick' "$DIR/target_raw.txt" | tail -n 1)
  [[ -n "$line" ]] && kv summary "$line" >> "$tgt"
fi
sed 's/^/   /' "$tgt"
# the adversarial image (mk/bench.mk: bench/cm_tick_adv.c in place of cm_tick.c)
tga="$DIR/target_adv.txt"
: > "$tga"; rm -f "$DIR/target_adv_raw.txt"
adv_elf="$BUILD/target/fw-qemu-adv.elf"
if ! "$MAKE" --no-print-directory BUILD="$BUILD" "$adv_elf" > "$DIR/target_adv_build.txt" 2>&1; then
  kv status failed >> "$tga"; kv reason "the adversarial target build failed: $(grep -m1 -E 'error|Error' "$DIR/target_adv_build.txt" | cut -c1-200)" >> "$tga"
elif scripts/target_insn_count.py "$adv_elf" --ticks "$TARGET_TICKS" > "$DIR/target_adv_raw.txt" 2>&1; then
  kv status measured >> "$tga"; kv method "scripts/target_insn_count.py $adv_elf --ticks $TARGET_TICKS" >> "$tga"
  kv body full_tick >> "$tga"
  line=$(grep -E 'instructions per tick' "$DIR/target_adv_raw.txt" | tail -n 1)
  [[ -n "$line" ]] && kv summary "$line" >> "$tga"
else
  kv status failed >> "$tga"; kv reason "scripts/target_insn_count.py failed: $(tail -n 1 "$DIR/target_adv_raw.txt")" >> "$tga"
fi
sed 's/^/   /' "$tga"

# ---- 5. host-in-the-loop lockstep real-time factor ------------------------------------------
# In order of preference: hostsim's own bench entry (a `hostsim-bench` make target, or an
# executable hostsim/bench.sh or scripts/hostsim_bench.sh, printing hostsim's closing line
# "... real-time factor X ..."); else the lockstep pair of make run (scripts/run_scenario.sh:
# hostsim --lockstep with fw_host as the commander) on data/scenarios/s4.ini, run by
# bench/hostsim_lockstep.sh without the logger and the report.
echo "== bench 5/5: host-in-the-loop lockstep real-time factor"
hs="$DIR/hostsim.txt"
: > "$hs"; rm -f "$DIR/hostsim_raw.txt"
entry=""
if grep -qsE '^hostsim-bench:' mk/*.mk; then entry="make hostsim-bench"
elif [[ -x hostsim/bench.sh ]]; then entry="hostsim/bench.sh"
elif [[ -x scripts/hostsim_bench.sh ]]; then entry="scripts/hostsim_bench.sh"
elif grep -qs 'bin/fw_host' mk/*.mk && grep -qs 'HOSTSIM_BIN' mk/hostsim.mk && [[ -f data/scenarios/s4.ini ]]; then
  entry="bench/hostsim_lockstep.sh"
fi
rc=1
case "$entry" in
  "make hostsim-bench")
    "$MAKE" --no-print-directory BUILD="$BUILD" hostsim-bench > "$DIR/hostsim_raw.txt" 2>&1; rc=$? ;;
  bench/hostsim_lockstep.sh)
    if "$MAKE" --no-print-directory -j2 BUILD="$BUILD" "$BUILD/bin/fw_host" "$BUILD/bin/hostsim" > "$DIR/hostsim_build.txt" 2>&1; then
      bench/hostsim_lockstep.sh "$BUILD" data/scenarios/s4.ini "$DIR/hostsim_run" > "$DIR/hostsim_raw.txt" 2>&1; rc=$?
    else
      echo "build of fw_host/hostsim failed: $(grep -m1 -E 'error|Error' "$DIR/hostsim_build.txt" | cut -c1-200)" > "$DIR/hostsim_raw.txt"
    fi ;;
  "") ;;
  *) FW_BUILD="$BUILD" BUILD="$BUILD" timeout 600 "$entry" > "$DIR/hostsim_raw.txt" 2>&1; rc=$? ;;
esac
if [[ -z "$entry" ]]; then
  kv status not_measured >> "$hs"
  kv reason "no lockstep entry: no hostsim-bench make target, no hostsim/bench.sh or scripts/hostsim_bench.sh, and no fw_host (the commander) to pair hostsim --lockstep with" >> "$hs"
else
  rtf=$(grep -oE 'real-time factor [0-9.]+' "$DIR/hostsim_raw.txt" | tail -n 1 | awk '{print $3}')
  kv method "$entry" >> "$hs"
  if [[ $rc -eq 0 && -n "$rtf" ]]; then
    kv status measured >> "$hs"; kv rtf "$rtf" >> "$hs"
    kv line "$(grep -E 'real-time factor' "$DIR/hostsim_raw.txt" | tail -n 1 | cut -c1-400)" >> "$hs"
    kv setup "$(grep -E '^scenario=' "$DIR/hostsim_raw.txt" | tail -n 1)" >> "$hs"
  else
    kv status failed >> "$hs"
    kv reason "$entry failed (exit status $rc$([[ -z "$rtf" ]] && echo ', no real-time factor line')): $(tail -n 1 "$DIR/hostsim_raw.txt" | cut -c1-200)" >> "$hs"
  fi
fi
sed 's/^/   /' "$hs"

{ kv loadavg_end "$(cut -d' ' -f1-3 /proc/loadavg)"; kv wall_s "$(( $(date +%s) - t_begin ))"; } >> "$DIR/machine.txt"
python3 bench/report.py results "$DIR" "$OUT" || { echo "bench: report.py failed"; exit 1; }
echo "bench: wrote $OUT ($(( $(date +%s) - t_begin )) s)"

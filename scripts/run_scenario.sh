#!/usr/bin/env bash
# scripts/run_scenario.sh SCENARIO [BUILD] - the main job (make run): a host-in-the-loop run of a
# collaborative cell. hostsim (ODE, Panda from data/panda.urdf, the person from the scenario's
# trace) and fw_host (the firmware) run as separate processes talking LCM on loopback; lcm-logger
# records the bus. Writes runs/<run_uid>/:
#   fw.lcmlog    the firmware's own flight record (every input with its verdict, every output;
#                lossless by design: a drop is counted, recorded, and fails the run)
#   run.lcmlog   the bus as lcm-logger saw it (the simulator's view, SIM_TRUTH included)
#   cell.key     a fresh key for this run (mode 600, never committed): hostsim signs the
#                skeleton stream with it, fw_host refuses frames without its HMAC tag
#   scenario.ini, trace.csv, manifest.json, report/, SHA256SUMS, fw_host.log, hostsim.log
# and ends with a one-line summary (lost=fw:N,bus:N: events missing from each log).
#   MODE=lockstep (default): hostsim steps on each command, fw_host on the virtual clock
#                 (bit-reproducible); MODE=free-run: real-time pacing, fw_host --hal real
#                 under SCHED_FIFO where permitted.
# Exit status: 0 done, 1 a process failed or the firmware record is incomplete, 2 bad scenario.
# OVERLAY="FILE [FILE...]" (make run OVERLAY=FILE): scenario keys over the scenario's, in order
# (e.g. make calibrate's recommended.ini): fw_host --overlay, hostsim from the scenario as run
# (fwsim --print-scenario); the run directory's scenario.ini is then the scenario as run, with
# scenario-base.ini and overlay-N.ini beside it.
# For tests: RUN_VIZ=0 skips the 3D scene; RUN_DURATION=S shortens the run; FW_HOST_ARGS="..." adds fw_host options (e.g. a tiny
# record ring and a stalled writer, to see a drop fail the run).
set -euo pipefail
SCENARIO=${1:-s4}
BUILD=${2:-build}
VENV_PY=${VENV_PY:-$BUILD/venv/bin/python}
case "$SCENARIO" in
  */*|*.ini) SC_FILE=$SCENARIO ;;
  *) SC_FILE=data/scenarios/$SCENARIO.ini ;;
esac
[[ -f "$SC_FILE" ]] || { echo "run: no scenario file $SC_FILE" >&2; exit 2; }

OVERLAYS=()
# shellcheck disable=SC2206
[[ -n "${OVERLAY:-}" ]] && OVERLAYS=($OVERLAY)
OV_ARGS=()
for ov in "${OVERLAYS[@]}"; do
  [[ -f "$ov" ]] || { echo "run: no overlay file $ov" >&2; exit 2; }
  OV_ARGS+=(--overlay "$ov")
done
SC_RUN=$SC_FILE  # what hostsim's parameters are read from: the scenario as run
if [[ ${#OV_ARGS[@]} -gt 0 ]]; then
  SC_RUN=$(mktemp --suffix=.ini)
  "$BUILD/bin/fwsim" --scenario "$SC_FILE" "${OV_ARGS[@]}" --print-scenario > "$SC_RUN" || { rm -f "$SC_RUN"; exit 2; }
fi

MODE=${MODE:-lockstep}
case "$MODE" in lockstep|free-run) ;; *) echo "run: MODE is lockstep or free-run, not $MODE" >&2; exit 2 ;; esac

# What hostsim needs from the scenario: q0, trace, phase, duration, period, seed. A relative trace
# path resolves as the firmware resolves it: next to the scenario file, then in its parents.
eval "$("$VENV_PY" - "$SC_RUN" <<'PY'
import configparser, os, shlex, sys
sys.path.insert(0, 'tools')
from panda_facts import Q_READY  # Franka's ready pose, generated from firmware/kin
c = configparser.ConfigParser(inline_comment_prefixes=('#',))
c.read(sys.argv[1])
g = lambda s, k, d: c.get(s, k, fallback=d).strip()
source = g('human', 'source', 'none')
trace = g('human', 'trace', 'none') if source == 'trace' else ''
if source == 'synthetic':
    sys.exit("run: the scenario's person is synthetic (fwsim only); make run needs human.source = trace")
if trace and not os.path.isabs(trace):
    d = os.path.dirname(os.path.abspath(sys.argv[1]))
    while True:
        if os.path.exists(os.path.join(d, trace)):
            trace = os.path.relpath(os.path.join(d, trace))
            break
        if d == os.path.dirname(d):
            sys.exit(f"run: human.trace {trace}: no such file next to the scenario or in a parent directory")
        d = os.path.dirname(d)
vals = dict(Q0=g('scene', 'q0_rad', ','.join(repr(q) for q in Q_READY)).replace(' ', ''),
            TRACE=trace, PHASE=g('human', 'phase_s', '0'), DURATION=g('scenario', 'duration_s', '30'),
            PERIOD=g('timing', 'period_s', '0.001'), SEED=g('scenario', 'seed', '1'))
for k, v in vals.items():
    print(f"{k}={shlex.quote(v)}")
PY
)"

commit=$(git rev-parse --short=12 HEAD 2>/dev/null || echo unknown)
[[ -n "$(git status --porcelain 2>/dev/null)" ]] && commit="$commit-dirty"
run_uid="$(date -u +%Y%m%dT%H%M%SZ)-$(basename "$SC_FILE" .ini)-$commit"
RUN_DIR=runs/$run_uid
mkdir -p "$RUN_DIR"
if [[ $SC_RUN == "$SC_FILE" ]]; then
  cp "$SC_FILE" "$RUN_DIR/scenario.ini"
else  # the report and viz read scenario.ini: the scenario as run; the file and overlays beside it
  mv "$SC_RUN" "$RUN_DIR/scenario.ini"
  cp "$SC_FILE" "$RUN_DIR/scenario-base.ini"
  for i in "${!OVERLAYS[@]}"; do cp "${OVERLAYS[$i]}" "$RUN_DIR/overlay-$((i + 1)).ini"; done
fi
[[ -n "$TRACE" ]] && cp "$TRACE" "$RUN_DIR/trace.csv"

# A port of our own on loopback (ttl=0: nothing leaves the machine).
PORT=$((7700 + RANDOM % 200))
URL="udpm://239.255.76.67:$PORT?ttl=0&recv_buf_size=4194304"  # 4 MB: the logger keeps up at 1 kHz
pids=()
cleanup() { for p in "${pids[@]:-}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; }
trap cleanup EXIT

# The logger must not fall behind (UDP: a starved receiver drops): above-normal priority if root.
NICE=(); [[ $(id -u) -eq 0 ]] && NICE=(nice -n -10)
# The cell key of this run: 32 random bytes as 64 hex digits, readable by the owner only.
(umask 077 && od -An -N32 -tx1 /dev/urandom | tr -d ' \n' > "$RUN_DIR/cell.key" && echo >> "$RUN_DIR/cell.key")
"${NICE[@]}" lcm-logger --lcm-url="$URL" -q -f "$RUN_DIR/run.lcmlog" & pids+=($!)
FW_ARGS=(--scenario "$SC_FILE" "${OV_ARGS[@]}" --lcm-url "$URL" --status-timeout 1.0 --record "$RUN_DIR/fw.lcmlog" --key "$RUN_DIR/cell.key"
         --run-id "$run_uid" --git-commit "$commit")
# shellcheck disable=SC2206
[[ -n "${FW_HOST_ARGS:-}" ]] && FW_ARGS+=($FW_HOST_ARGS)
[[ -n "${RUN_DURATION:-}" ]] && DURATION=$RUN_DURATION
SIM_ARGS=(--lockstep --key "$RUN_DIR/cell.key")
if [[ $MODE == free-run ]]; then
  FW_ARGS+=(--hal real --status-timeout 0.02)
  SIM_ARGS=(--free-run --key "$RUN_DIR/cell.key")
fi
"$BUILD/bin/fw_host" "${FW_ARGS[@]}" > "$RUN_DIR/fw_host.log" 2>&1 & FW_PID=$!
sleep 0.5
trace_args=()
[[ -n "$TRACE" ]] && trace_args=(--trace "$TRACE" --phase-offset "$PHASE")
set +e
"$BUILD/bin/hostsim" "${SIM_ARGS[@]}" --duration "$DURATION" --period "$PERIOD" --seed "$SEED" --q0 "$Q0" \
  "${trace_args[@]}" --lcm-url "$URL" > "$RUN_DIR/hostsim.log" 2>&1
sim_rc=$?
kill -TERM "$FW_PID" 2>/dev/null
wait "$FW_PID"
fw_rc=$?
set -e
sleep 0.3
cleanup
pids=()
if [[ $sim_rc -ne 0 ]]; then
  echo "run: hostsim failed (exit $sim_rc), see $RUN_DIR/hostsim.log" >&2
  tail -n 5 "$RUN_DIR/hostsim.log" >&2
  exit 1
fi
if [[ $fw_rc -ne 0 && $fw_rc -ne 3 ]]; then
  echo "run: fw_host failed (exit $fw_rc), see $RUN_DIR/fw_host.log" >&2
  tail -n 5 "$RUN_DIR/fw_host.log" >&2
  exit 1
fi

# Manifest: what ran, from what, with what.
"$VENV_PY" - "$RUN_DIR" "$SC_FILE" "$commit" "$SEED" "$BUILD" <<'PY'
import hashlib, json, os, platform, subprocess, sys
run_dir, sc, commit, seed, build = sys.argv[1:]
def ver(cmd):
    try:
        return subprocess.run(cmd, capture_output=True, text=True, timeout=10).stdout.strip().splitlines()[0]
    except Exception as e:  # a missing tool is recorded, not fatal
        return f"unavailable ({e.__class__.__name__})"
man = dict(run_uid=os.path.basename(run_dir), git_commit=commit, scenario=sc,
           scenario_sha256=hashlib.sha256(open(sc, 'rb').read()).hexdigest(), seed=int(seed),
           host=platform.node(), python=platform.python_version(),
           tools=dict(cc=ver(['cc', '--version']), lcm_logger=ver(['dpkg-query', '-W', '-f=${Version}', 'liblcm-bin']),
                      ode=ver(['dpkg-query', '-W', '-f=${Version}', 'libode-dev']),
                      urdfdom=ver(['dpkg-query', '-W', '-f=${Version}', 'liburdfdom-dev'])),
           mode=os.environ.get('MODE', 'lockstep'),
           logs={'fw.lcmlog': "the firmware's flight record (fw_host --record)",
                 'run.lcmlog': 'the bus as lcm-logger recorded it (SIM_TRUTH included)'},
           processes=['hostsim', 'fw_host', 'lcm-logger'], overlays=os.environ.get('OVERLAY', '').split())
json.dump(man, open(os.path.join(run_dir, 'manifest.json'), 'w'), indent=2)
PY

# The run in 3D: report/scene.html and scene.png (the report's hero image), before the report.
viz_rc=0
if [[ "${RUN_VIZ:-1}" != 0 ]]; then  # RUN_VIZ=0 (tests): no 3D scene
  PYTHONPATH="tools:$BUILD/lcmtypes/python" FWCLI="$BUILD/bin/fwcli" "$VENV_PY" -m viz "$RUN_DIR" --quiet || viz_rc=$?
fi
report_rc=0
PYTHONPATH="tools:$BUILD/lcmtypes/python" "$VENV_PY" -m report "$RUN_DIR" --quiet > "$RUN_DIR/summary.txt" || report_rc=$?
(cd "$RUN_DIR" && find . -type f ! -name SHA256SUMS ! -name cell.key -print0 | sort -z | xargs -0 sha256sum > SHA256SUMS)
echo "run: $RUN_DIR"
tail -n 1 "$RUN_DIR/summary.txt"
if [[ $fw_rc -eq 3 || $report_rc -eq 3 ]]; then
  echo "run: the firmware's flight record is incomplete (see $RUN_DIR/fw_host.log and the report's first lines)" >&2
  exit 1
fi
[[ $viz_rc -eq 0 ]] || { echo "run: viz failed (exit $viz_rc): no report/scene.html" >&2; exit 1; }
if [[ $report_rc -ne 0 ]]; then
  echo "run: report failed (exit $report_rc)" >&2
  exit 1
fi

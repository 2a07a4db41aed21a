#!/usr/bin/env bash
# scripts/run_scenario.sh SCENARIO [BUILD] - the main job (make run): a host-in-the-loop run of a
# collaborative cell. hostsim (ODE, Panda from data/panda.urdf, the person from the scenario's
# trace) and fw_host (the firmware) run as separate processes talking LCM on loopback, in
# lockstep; lcm-logger records the bus. Writes runs/<run_uid>/ with the LCM log (standard LCM
# log format), the scenario file, a manifest (git commit, scenario hash, seed, tool versions),
# the report and SHA256SUMS, and ends with a one-line summary.
set -euo pipefail
SCENARIO=${1:-s4}
BUILD=${2:-build}
VENV_PY=${VENV_PY:-$BUILD/venv/bin/python}
case "$SCENARIO" in
  */*|*.ini) SC_FILE=$SCENARIO ;;
  *) SC_FILE=data/scenarios/$SCENARIO.ini ;;
esac
[[ -f "$SC_FILE" ]] || { echo "run: no scenario file $SC_FILE" >&2; exit 2; }

# What hostsim needs from the scenario: q0, trace, phase, duration, period, seed.
eval "$("$VENV_PY" - "$SC_FILE" <<'PY'
import configparser, shlex, sys
sys.path.insert(0, 'tools')
from panda_facts import Q_READY  # Franka's ready pose, generated from firmware/kin
c = configparser.ConfigParser(inline_comment_prefixes=('#',))
c.read(sys.argv[1])
g = lambda s, k, d: c.get(s, k, fallback=d).strip()
source = g('human', 'source', 'none')
trace = g('human', 'trace', 'none') if source == 'trace' else ''
if source == 'synthetic':
    sys.exit("run: the scenario's person is synthetic (fwsim only); make run needs human.source = trace")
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
cp "$SC_FILE" "$RUN_DIR/scenario.ini"
[[ -n "$TRACE" ]] && cp "$TRACE" "$RUN_DIR/trace.csv"

# A port of our own on loopback (ttl=0: nothing leaves the machine).
PORT=$((7700 + RANDOM % 200))
URL="udpm://239.255.76.67:$PORT?ttl=0&recv_buf_size=4194304"  # 4 MB: the logger keeps up at 1 kHz
pids=()
cleanup() { for p in "${pids[@]:-}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; }
trap cleanup EXIT

# The logger must not fall behind (UDP: a starved receiver drops): above-normal priority if root.
NICE=(); [[ $(id -u) -eq 0 ]] && NICE=(nice -n -10)
"${NICE[@]}" lcm-logger --lcm-url="$URL" -q -f "$RUN_DIR/run.lcmlog" & pids+=($!)
"$BUILD/bin/fw_host" --scenario "$SC_FILE" --lcm-url "$URL" --status-timeout 1.0 > "$RUN_DIR/fw_host.log" 2>&1 & FW_PID=$!
pids+=($FW_PID)
sleep 0.5
trace_args=()
[[ -n "$TRACE" ]] && trace_args=(--trace "$TRACE" --phase-offset "$PHASE")
set +e
"$BUILD/bin/hostsim" --lockstep --duration "$DURATION" --period "$PERIOD" --seed "$SEED" --q0 "$Q0" \
  "${trace_args[@]}" --lcm-url "$URL" > "$RUN_DIR/hostsim.log" 2>&1
sim_rc=$?
set -e
kill -TERM "$FW_PID" 2>/dev/null || true
sleep 0.5
cleanup
pids=()
if [[ $sim_rc -ne 0 ]]; then
  echo "run: hostsim failed (exit $sim_rc), see $RUN_DIR/hostsim.log" >&2
  tail -n 5 "$RUN_DIR/hostsim.log" >&2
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
           processes=['hostsim --lockstep', 'fw_host --hal virtual', 'lcm-logger'])
json.dump(man, open(os.path.join(run_dir, 'manifest.json'), 'w'), indent=2)
PY

if [[ -d tools/report ]]; then
  PYTHONPATH="tools:$BUILD/lcmtypes/python" "$VENV_PY" -m report "$RUN_DIR/run.lcmlog" --out "$RUN_DIR/report" \
    --scenario "$SC_FILE" | tail -n 1 > "$RUN_DIR/summary.txt"
fi
(cd "$RUN_DIR" && find . -type f ! -name SHA256SUMS -print0 | sort -z | xargs -0 sha256sum > SHA256SUMS)
echo "run: $RUN_DIR"
if [[ -s "$RUN_DIR/summary.txt" ]]; then
  cat "$RUN_DIR/summary.txt"
else
  grep -E 'real-time factor' "$RUN_DIR/hostsim.log" | tail -n 1
fi

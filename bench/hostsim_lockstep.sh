#!/usr/bin/env bash
# bench/hostsim_lockstep.sh BUILD SCENARIO_INI LOG_DIR - the host-in-the-loop run of make run
# (scripts/run_scenario.sh: hostsim --lockstep and fw_host as separate processes on loopback
# LCM), without the logger and the report, for its real-time factor: hostsim steps only when
# fw_host's PANDA_COMMAND for the step has arrived, so its closing line
#   hostsim: lockstep, N steps (T s simulated) in W s wall, real-time factor X; ...
# measures the whole loop (ODE step, LCM both ways, the firmware tick in fw_host).
# Prints that line; exit status non-zero if hostsim failed or printed none.
set -uo pipefail
BUILD=$1; SC=$2; LOG_DIR=$3
mkdir -p "$LOG_DIR"
eval "$(python3 - "$SC" <<'PY'
import configparser, shlex, sys
c = configparser.ConfigParser(inline_comment_prefixes=('#',))
c.read(sys.argv[1])
g = lambda s, k, d: c.get(s, k, fallback=d).strip()
trace = g('human', 'trace', '') if g('human', 'source', 'none') == 'trace' else ''
vals = dict(Q0=g('scene', 'q0_rad', '0,-0.785398163,0,-2.35619449,0,1.57079633,0.785398163').replace(' ', ''),
            TRACE=trace, PHASE=g('human', 'phase_s', '0'), DURATION=g('scenario', 'duration_s', '30'),
            PERIOD=g('timing', 'period_s', '0.001'), SEED=g('scenario', 'seed', '1'))
for k, v in vals.items():
    print(f"{k}={shlex.quote(v)}")
PY
)"
PORT=$((7900 + RANDOM % 90))
URL="udpm://239.255.76.67:$PORT?ttl=0"
KEY="$LOG_DIR/cell.key"  # signed skeletons, as in make run (the HMAC is part of the loop's cost)
(umask 077 && od -An -N32 -tx1 /dev/urandom | tr -d ' \n' > "$KEY" && echo >> "$KEY")
"$BUILD/bin/fw_host" --scenario "$SC" --lcm-url "$URL" --key "$KEY" --quiet > "$LOG_DIR/fw_host.log" 2>&1 &
fw_pid=$!
trap 'kill -TERM "$fw_pid" 2>/dev/null; wait "$fw_pid" 2>/dev/null' EXIT
sleep 0.5
trace_args=()
[[ -n "$TRACE" ]] && trace_args=(--trace "$TRACE" --phase-offset "$PHASE")
timeout 600 "$BUILD/bin/hostsim" --lockstep --duration "$DURATION" --period "$PERIOD" --seed "$SEED" --q0 "$Q0" \
  "${trace_args[@]}" --key "$KEY" --lcm-url "$URL" > "$LOG_DIR/hostsim.log" 2>&1
rc=$?
line=$(grep -E 'real-time factor' "$LOG_DIR/hostsim.log" | tail -n 1)
echo "scenario=$SC duration=$DURATION period=$PERIOD"
echo "$line"
[[ $rc -eq 0 && -n "$line" ]]

"""Record a short closed-loop run (fw_host + hostsim + lcm-logger on a private LCM URL) into an
LCM log, and check that the recording is complete. Used by the tests; also handy by hand:

    python -m report.record --out RUN.lcmlog [--scenario FILE] [--trace CSV] [--duration S] [--port N]

The logger asks for a 4 MB receive buffer (recv_buf_size): with the default one a loaded machine
drops UDP datagrams, and a log that lost an input can no longer be replayed bit-exactly.
"""

import argparse
import os
import signal
import subprocess
import sys
import time

from panda_facts import Q_READY

Q0 = ",".join(repr(q) for q in Q_READY)  # hostsim's --q0: Franka's ready pose


def binaries(root="."):
    build = os.environ.get("FW_BUILD", "build")
    if not os.path.isabs(build):
        build = os.path.join(root, build)
    return (os.environ.get("FW_HOST_BIN", os.path.join(build, "bin", "fw_host")),
            os.environ.get("HOSTSIM_BIN_PATH", os.path.join(build, "bin", "hostsim")))


def _stop(p):
    if p is not None and p.poll() is None:
        p.send_signal(signal.SIGINT)
        try:
            p.wait(timeout=5)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait()


def record(out, port, scenario="data/scenarios/s4.ini", trace="data/traces/reach_withdraw.csv", duration=3.0,
           root=".", timeout=120.0):
    """One run; returns hostsim's exit status. Every process is stopped before returning."""
    fw_host, hostsim = binaries(root)
    url = f"udpm://239.255.76.67:{port}?ttl=0"
    procs = []
    try:
        logger = subprocess.Popen(["lcm-logger", f"--lcm-url={url}&recv_buf_size=4194304", "-f", "-q", out],
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        procs.append(logger)
        time.sleep(0.3)
        fw = subprocess.Popen([fw_host, "--scenario", scenario, "--lcm-url", url, "--quiet"],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        procs.append(fw)
        time.sleep(0.3)
        sim = subprocess.run([hostsim, "--trace", trace, "--duration", str(duration), "--q0", Q0, "--lcm-url", url],
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=timeout)
        time.sleep(0.2)
        _stop(fw)
        time.sleep(0.3)
        return sim.returncode
    finally:
        for p in reversed(procs):
            _stop(p)


def completeness(path):
    """None if every PANDA_STATUS utime follows the previous by one step and is answered by a
    PANDA_COMMAND and an FW_TELEMETRY of the same utime; else what is missing."""
    import lcm
    from drake import lcmt_panda_command, lcmt_panda_status
    from hrc import lcmt_fw_telemetry

    st, cmd, tel = [], set(), set()
    log = lcm.EventLog(path, "r")
    for ev in log:
        if ev.channel == "PANDA_STATUS":
            st.append(lcmt_panda_status.decode(ev.data).utime)
        elif ev.channel == "PANDA_COMMAND":
            cmd.add(lcmt_panda_command.decode(ev.data).utime)
        elif ev.channel == "FW_TELEMETRY":
            tel.add(lcmt_fw_telemetry.decode(ev.data).utime)
    log.close()
    uniq = sorted(set(st))
    if len(uniq) < 2:
        return "fewer than two PANDA_STATUS"
    step = uniq[1] - uniq[0]
    for a, b in zip(uniq, uniq[1:]):
        if b - a != step:
            return f"PANDA_STATUS utime jumps {a} -> {b}"
    for u in uniq:
        if u not in cmd or u not in tel:
            return f"status utime {u} has no recorded PANDA_COMMAND/FW_TELEMETRY"
    return None


def record_complete(out, port, attempts=4, **kw):
    """record() until the log is complete (the recorder may drop datagrams on a loaded machine);
    returns (attempts used, None) or raises RuntimeError with the last problem."""
    problems = []
    for i in range(attempts):
        rc = record(out, port + i, **kw)
        problem = f"hostsim exit status {rc}" if rc != 0 else completeness(out)
        if problem is None:
            return i + 1
        problems.append(f"port {port + i}: {problem}")
    raise RuntimeError(f"no complete recording in {attempts} attempts: " + "; ".join(problems))


def main(argv=None):
    p = argparse.ArgumentParser(prog="report.record", description=__doc__.split("\n\n")[0])
    p.add_argument("--out", required=True, metavar="RUN.lcmlog")
    p.add_argument("--scenario", default="data/scenarios/s4.ini")
    p.add_argument("--trace", default="data/traces/reach_withdraw.csv")
    p.add_argument("--duration", type=float, default=3.0, metavar="S")
    p.add_argument("--port", type=int, default=7790)
    a = p.parse_args(argv)
    n = record_complete(a.out, a.port, scenario=a.scenario, trace=a.trace, duration=a.duration)
    sys.stderr.write(f"report.record: wrote {a.out} (complete, attempt {n})\n")
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except (RuntimeError, OSError, ValueError) as e:
        sys.stderr.write(f"report.record: error: {e}\n")
        sys.exit(2)

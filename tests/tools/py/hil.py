"""Helpers of the host-in-the-loop tests: start hostsim + fw_host + lcm-logger on a private
loopback LCM port, and read a log back by channel."""

import os
import random
import subprocess
import sys
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
BUILD = os.path.join(ROOT, os.environ.get("FW_BUILD", "build")) if not os.path.isabs(
    os.environ.get("FW_BUILD", "build")) else os.environ["FW_BUILD"]
sys.path.insert(0, os.path.join(BUILD, "lcmtypes", "python"))

import lcm  # noqa: E402
from panda_facts import Q_READY  # noqa: E402  (tools/, on sys.path via conftest)

Q0 = ",".join(repr(q) for q in Q_READY)  # hostsim's --q0: Franka's ready pose


def url():
    # a private port on loopback; a 4 MB receive buffer so the logger keeps up at 1 kHz
    return f"udpm://239.255.76.67:{random.randint(7200, 7699)}?ttl=0&recv_buf_size=4194304"


def run_lockstep(tmp, scenario="data/scenarios/s4.ini", trace="data/traces/reach_withdraw.csv", duration=12.0):
    """One lockstep run; returns the log path."""
    u = url()
    log = os.path.join(str(tmp), f"run-{random.randint(0, 1 << 30)}.lcmlog")
    procs = []
    try:
        # the logger must not fall behind (UDP: a starved receiver drops): above-normal priority
        nice = ["nice", "-n", "-10"] if os.geteuid() == 0 else []
        procs.append(subprocess.Popen(nice + ["lcm-logger", f"--lcm-url={u}", "-q", "-f", log]))
        time.sleep(0.3)
        procs.append(subprocess.Popen([os.path.join(BUILD, "bin", "fw_host"), "--scenario", scenario, "--lcm-url", u,
                                       "--quiet", "--status-timeout", "1.0"], cwd=ROOT))
        time.sleep(0.3)
        sim = subprocess.run([os.path.join(BUILD, "bin", "hostsim"), "--lockstep", "--duration", str(duration),
                              "--q0", Q0, "--trace", trace, "--lcm-url", u], cwd=ROOT, capture_output=True,
                             text=True, timeout=120)
        assert sim.returncode == 0, sim.stderr
        time.sleep(0.3)
    finally:
        for p in reversed(procs):
            p.terminate()
        for p in procs:
            p.wait(timeout=10)
    return log


def read_log(path):
    """{channel: [raw bytes, ...]} in log order."""
    out = {}
    for ev in lcm.EventLog(path, "r"):
        out.setdefault(ev.channel, []).append(bytes(ev.data))
    return out

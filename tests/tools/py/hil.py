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


def run_lockstep(tmp, scenario="data/scenarios/s4.ini", trace="data/traces/reach_withdraw.csv", duration=12.0,
                 key_file=None):
    """One lockstep run into a fresh directory of tmp (fw.lcmlog: fw_host's flight record,
    run.lcmlog: the bus, cell.key: key_file's key or a fresh one); returns the directory."""
    from report import record
    d = os.path.join(str(tmp), f"run-{random.randint(0, 1 << 30)}")
    sim_rc, fw_rc, err = record.record(d, random.randint(7200, 7699), scenario=scenario, trace=trace,
                                       duration=duration, root=ROOT, bus=True, key_file=key_file)
    assert sim_rc == 0 and fw_rc == 0, err
    return d


def read_log(path):
    """{channel: [raw bytes, ...]} in log order."""
    out = {}
    for ev in lcm.EventLog(path, "r"):
        out.setdefault(ev.channel, []).append(bytes(ev.data))
    return out

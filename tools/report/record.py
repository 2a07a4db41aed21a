"""Record a short closed-loop run (fw_host + hostsim on a private loopback LCM URL, optionally
lcm-logger for the bus) into a directory laid out like a make-run directory:

    DIR/fw.lcmlog    fw_host's flight record (always complete, or fw_host exits 3)
    DIR/run.lcmlog   the bus as lcm-logger saw it (with bus=True)
    DIR/cell.key     the run's key (hostsim signs the skeletons, fw_host checks the tags)

    python -m report.record --out DIR [--scenario FILE] [--trace CSV] [--duration S] [--port N] [--bus]

Used by the tests; handy by hand. There is no retry: the flight record is lossless by design
(fw_host's ring and writer thread), and a run whose record is incomplete is an error.
"""

import argparse
import os
import secrets
import signal
import subprocess
import sys
import time

from panda_facts import Q_READY

from . import completeness

Q0 = ",".join(repr(q) for q in Q_READY)  # hostsim's --q0: Franka's ready pose


def binaries(root="."):
    build = os.environ.get("FW_BUILD", "build")
    if not os.path.isabs(build):
        build = os.path.join(root, build)
    return (os.environ.get("FW_HOST_BIN", os.path.join(build, "bin", "fw_host")),
            os.environ.get("HOSTSIM_BIN_PATH", os.path.join(build, "bin", "hostsim")))


def write_key(path):
    """A fresh cell key as make run writes it: 64 hex digits, mode 600."""
    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
    with os.fdopen(fd, "w") as f:
        f.write(secrets.token_hex(32) + "\n")


def _stop(p):
    """SIGTERM and wait; returns the exit status."""
    if p.poll() is None:
        p.send_signal(signal.SIGTERM)
    try:
        return p.wait(timeout=20)
    except subprocess.TimeoutExpired:
        p.kill()
        return p.wait()


def record(out_dir, port, scenario="data/scenarios/s4.ini", trace="data/traces/reach_withdraw.csv", duration=3.0,
           root=".", timeout=120.0, bus=False, fw_args=(), sim_args=(), key_file=None):
    """One run into out_dir; returns (hostsim exit status, fw_host exit status, fw_host stderr).
    key_file: the cell key to use (copied to out_dir/cell.key); default a fresh one."""
    fw_host, hostsim = binaries(root)
    os.makedirs(out_dir, exist_ok=True)
    key = os.path.join(out_dir, "cell.key")
    if key_file:
        with open(key_file) as f:
            text = f.read()
        fd = os.open(key, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
        with os.fdopen(fd, "w") as f:
            f.write(text)
    else:
        write_key(key)
    url = f"udpm://239.255.76.67:{port}?ttl=0&recv_buf_size=4194304"
    logger = None
    fw_err = os.path.join(out_dir, "fw_host.log")
    try:
        if bus:
            logger = subprocess.Popen(["lcm-logger", f"--lcm-url={url}", "-f", "-q", os.path.join(out_dir, "run.lcmlog")],
                                      stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            time.sleep(0.3)
        with open(fw_err, "w") as err:
            fw = subprocess.Popen([fw_host, "--scenario", scenario, "--lcm-url", url, "--status-timeout", "1.0",
                                   "--record", os.path.join(out_dir, "fw.lcmlog"), "--key", key, *fw_args],
                                  stdout=subprocess.DEVNULL, stderr=err, cwd=root)
            time.sleep(0.3)
            sim = subprocess.run([hostsim, "--lockstep", "--trace", trace, "--duration", str(duration), "--q0", Q0,
                                  "--lcm-url", url, "--key", key, *sim_args], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                 timeout=timeout, cwd=root)
            fw_rc = _stop(fw)
    finally:
        if logger is not None:
            time.sleep(0.2)
            _stop(logger)
    with open(fw_err) as f:
        return sim.returncode, fw_rc, f.read()


def main(argv=None):
    p = argparse.ArgumentParser(prog="report.record", description=__doc__.split("\n\n")[0])
    p.add_argument("--out", required=True, metavar="DIR")
    p.add_argument("--scenario", default="data/scenarios/s4.ini")
    p.add_argument("--trace", default="data/traces/reach_withdraw.csv")
    p.add_argument("--duration", type=float, default=3.0, metavar="S")
    p.add_argument("--port", type=int, default=7790)
    p.add_argument("--bus", action="store_true", help="also record the bus with lcm-logger (DIR/run.lcmlog)")
    a = p.parse_args(argv)
    sim_rc, fw_rc, _ = record(a.out, a.port, scenario=a.scenario, trace=a.trace, duration=a.duration, bus=a.bus)
    c = completeness.check_record(os.path.join(a.out, "fw.lcmlog"))
    sys.stderr.write(f"report.record: hostsim exit {sim_rc}, fw_host exit {fw_rc}; {c.line()}\n")
    return 0 if (sim_rc == 0 and fw_rc == 0 and c.lost == 0 and c.finished) else 1


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except (RuntimeError, OSError, ValueError) as e:
        sys.stderr.write(f"report.record: error: {e}\n")
        sys.exit(2)

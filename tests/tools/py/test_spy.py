"""spy (tools/spy): --once --json lists every channel of a log with its count, rate, type (by
fingerprint) and last decoded message; live, it counts what is published on the bus."""

import json
import math
import os
import subprocess
import sys

import lcm
import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
# The generated LCM Python types (mk/tools.mk exports LCMTYPES_PY; else $FW_BUILD/lcmtypes/python).
_BUILD = os.path.join(ROOT, os.environ.get("FW_BUILD", "build"))
sys.path.insert(0, os.path.abspath(os.environ.get("LCMTYPES_PY", os.path.join(_BUILD, "lcmtypes", "python"))))


def spy_cmd(*args):
    return [sys.executable, "-m", "spy", *args]


def env():
    e = dict(os.environ)
    e["PYTHONPATH"] = os.pathsep.join(sys.path)
    return e


def write_log(path):
    """PANDA_STATUS 50 x at 100 Hz, FW_TELEMETRY 20 x at 10 Hz, a foreign channel 5 x."""
    from drake import lcmt_panda_status
    from hrc import lcmt_fw_telemetry
    log = lcm.EventLog(path, "w", overwrite=True)
    t0 = 1_700_000_000_000_000
    for k in range(50):
        m = lcmt_panda_status()
        m.utime, m.num_joints = 1000 * k, 7
        for f in ("joint_position", "joint_position_desired", "joint_velocity", "joint_velocity_desired",
                  "joint_acceleration_desired", "joint_torque", "joint_torque_desired", "joint_torque_external"):
            setattr(m, f, [0.1 * k + j for j in range(7)])
        log.write_event(t0 + 10_000 * k, "PANDA_STATUS", m.encode())
        if k < 20:
            t = lcmt_fw_telemetry()
            t.tick, t.mode, t.d_min = k, 3, (math.nan if k == 19 else 0.3)
            log.write_event(t0 + 100_000 * k + 5, "FW_TELEMETRY", t.encode())
        if k < 5:
            log.write_event(t0 + 10_000 * k + 7, "SOMEONE_ELSE", b"\x01\x02\x03\x04\x05\x06\x07\x08xyz")
    log.close()


def test_once_json_on_a_log_lists_every_channel_with_count_rate_type_and_last_message(tmp_path):
    path = str(tmp_path / "x.lcmlog")
    write_log(path)
    r = subprocess.run(spy_cmd("--log", path, "--once", "--json", "--quiet"), capture_output=True, text=True,
                       env=env(), cwd=ROOT, timeout=120)
    assert r.returncode == 0, r.stderr
    doc = json.loads(r.stdout)
    ch = {c["name"]: c for c in doc["channels"]}
    assert sorted(ch) == ["FW_TELEMETRY", "PANDA_STATUS", "SOMEONE_ELSE"]
    st, tel, other = ch["PANDA_STATUS"], ch["FW_TELEMETRY"], ch["SOMEONE_ELSE"]
    assert (st["count"], tel["count"], other["count"]) == (50, 20, 5)
    # the status' own utime steps 1 ms (a lockstep run written 10x slower than real time): its rate
    # is measured on that clock; the telemetry here has no increasing utime: receive time
    assert st["rate_hz"] == pytest.approx(1000.0, rel=1e-6) and st["rate_clock"] == "utime"
    assert tel["rate_hz"] == pytest.approx(10.0, rel=1e-6) and tel["rate_clock"] == "receive"
    assert (st["type"], tel["type"], other["type"]) == ("drake.lcmt_panda_status", "hrc.lcmt_fw_telemetry", None)
    assert st["last"]["utime"] == 49000 and st["last"]["joint_position"][2] == pytest.approx(4.9 + 2)
    assert tel["last"]["tick"] == 19 and tel["last"]["mode"] == 3 and tel["last"]["mode_name"] == "HOLD"
    assert tel["last"]["d_min"] is None  # NaN is written as null: strict JSON
    assert other["last"] is None


def test_once_json_live_counts_the_messages_published_on_the_bus():
    from hrc import lcmt_fw_telemetry
    url = f"udpm://239.255.76.67:{7300 + os.getpid() % 300}?ttl=0"
    p = subprocess.Popen(spy_cmd("--lcm-url", url, "--once", "--json", "--duration", "3"), stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True, env=env(), cwd=ROOT)
    try:
        line = p.stderr.readline()  # spy: listening on ... (after it subscribed)
        assert "listening" in line, line
        lc = lcm.LCM(url)
        for k in range(20):
            m = lcmt_fw_telemetry()
            m.tick = k
            lc.publish("FW_TELEMETRY", m.encode())
        out, err = p.communicate(timeout=60)
    finally:
        if p.poll() is None:
            p.kill()
            p.wait()
    assert p.returncode == 0, err
    ch = {c["name"]: c for c in json.loads(out)["channels"]}
    assert ch["FW_TELEMETRY"]["count"] == 20
    assert ch["FW_TELEMETRY"]["type"] == "hrc.lcmt_fw_telemetry"
    assert ch["FW_TELEMETRY"]["last"]["tick"] == 19


def test_help_and_bad_input():
    r = subprocess.run(spy_cmd("--help"), capture_output=True, text=True, env=env(), cwd=ROOT)
    assert r.returncode == 0 and "--once" in r.stdout and "space pause" in r.stdout
    r = subprocess.run(spy_cmd("--log", "/nonexistent.lcmlog", "--once", "--json"), capture_output=True, text=True,
                       env=env(), cwd=ROOT)
    assert r.returncode == 2 and r.stderr.strip().splitlines()[-1].startswith("spy: error:")
    r = subprocess.run(spy_cmd("--json"), capture_output=True, text=True, env=env(), cwd=ROOT)
    assert r.returncode == 2 and "spy: error: --json needs --once" in r.stderr

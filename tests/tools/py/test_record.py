"""The firmware's flight record (fw_host --record, firmware/port/host/fw_host/fwh_record.c): every
tick of every run is in it, even with both cores busy; a full ring is a counted, recorded drop
that fails the run; the real-time option keeps a free-running tick on time under load.

Loopback only; each test is bounded (lockstep runs of a few simulated seconds)."""

import contextlib
import os
import subprocess
import sys

import pytest

from report import completeness, record

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
_BUILD = os.path.join(ROOT, os.environ.get("FW_BUILD", "build"))
sys.path.insert(0, os.path.abspath(os.environ.get("LCMTYPES_PY", os.path.join(_BUILD, "lcmtypes", "python"))))
REPLAY = os.environ.get("REPLAY_BIN", os.path.join(_BUILD, "bin", "replay"))

import lcm  # noqa: E402


@contextlib.contextmanager
def cpu_load(n=2):
    """n busy processes (one per core here) for the duration of the block."""
    hogs = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(n)]
    try:
        yield
    finally:
        for h in hogs:
            h.kill()
        for h in hogs:
            h.wait()


def utimes(path, channel):
    from drake import lcmt_panda_command, lcmt_panda_status
    from hrc import lcmt_fw_telemetry
    t = {"PANDA_STATUS": lcmt_panda_status, "PANDA_COMMAND": lcmt_panda_command, "FW_TELEMETRY": lcmt_fw_telemetry}
    return [t[channel].decode(ev.data).utime for ev in lcm.EventLog(path, "r") if ev.channel == channel]


def telemetry(path):
    from hrc import lcmt_fw_telemetry
    return [lcmt_fw_telemetry.decode(ev.data) for ev in lcm.EventLog(path, "r") if ev.channel == "FW_TELEMETRY"]


# verifies: REQ-REC-001
def test_five_runs_with_both_cores_busy_give_complete_records_that_replay_identically(tmp_path):
    with cpu_load():
        for i in range(5):
            d = str(tmp_path / f"run{i}")
            sim_rc, fw_rc, err = record.record(d, 7900 + (os.getpid() % 50) * 6 + i, root=ROOT, duration=4.0)
            assert sim_rc == 0 and fw_rc == 0, err
            fw = os.path.join(d, "fw.lcmlog")
            c = completeness.check_record(fw)
            assert c.lost == 0 and c.finished, c.line()
            st = utimes(fw, "PANDA_STATUS")
            # every tick of the 4 s run, by utime: 0, 1000, ..., 4,000,000 us with no gap
            assert st == list(range(0, 4_000_001, 1000)), f"run {i}: statuses missing"
            assert utimes(fw, "PANDA_COMMAND") == st and utimes(fw, "FW_TELEMETRY") == st, f"run {i}"
            r = subprocess.run([REPLAY, d, "--quiet"], capture_output=True, text=True, timeout=120)
            assert r.returncode == 0 and r.stdout.strip() == f"identical: {len(st)} ticks", r.stdout


# verifies: REQ-REC-002
def test_a_full_ring_is_a_counted_drop_recorded_in_the_record_stated_in_the_summary_and_fails_the_run(tmp_path):
    from hrc import lcmt_record_status
    env = dict(os.environ, RUN_VIZ="0", RUN_DURATION="2", FW_HOST_ARGS="--record-ring 65536 --record-stall-ms 1500",
               VENV_PY=os.environ.get("VENV_PY", sys.executable))
    r = subprocess.run(["scripts/run_scenario.sh", "s4", os.environ.get("FW_BUILD", "build")], cwd=ROOT, env=env,
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 1, r.stdout + r.stderr
    run_dir = [l.split(" ", 1)[1] for l in r.stdout.splitlines() if l.startswith("run: ")][-1]
    summary = r.stdout.strip().splitlines()[-1]
    assert "the firmware's flight record is incomplete" in r.stderr
    # stated in the summary line, counted exactly
    fw = os.path.join(ROOT, run_dir, "fw.lcmlog")
    statuses = [lcmt_record_status.decode(ev.data) for ev in lcm.EventLog(fw, "r") if ev.channel == "RECORD_STATUS"]
    gaps = [s for s in statuses if s.why == s.WHY_GAP]
    final = statuses[-1]
    assert final.why == final.WHY_FINAL and final.dropped_events > 0
    assert sum(g.gap_events for g in gaps) == final.dropped_events
    assert final.offered_events == final.queued_events + final.dropped_events
    n_lost = int(summary.split("lost=fw:", 1)[1].split(",", 1)[0])
    assert n_lost == final.dropped_events, summary
    with open(os.path.join(ROOT, run_dir, "fw_host.log")) as f:
        log = f.read()
    assert f"{final.dropped_events} dropped" in log and "flight record is incomplete" in log
    with open(os.path.join(ROOT, run_dir, "report", "report.md")) as f:
        assert f.read().splitlines()[2].startswith("RECORD INCOMPLETE: ")
    rr = subprocess.run([REPLAY, os.path.join(ROOT, run_dir), "--quiet"], capture_output=True, text=True, timeout=120)
    assert rr.returncode == 4 and f"log incomplete: {final.dropped_events} events missing" in rr.stdout, rr.stdout
    subprocess.run(["rm", "-rf", os.path.join(ROOT, run_dir)])


def _fifo_permitted():
    return subprocess.run(["chrt", "-f", "1", "true"], capture_output=True).returncode == 0


@pytest.mark.skipif(not _fifo_permitted(), reason="SCHED_FIFO is not permitted here (needs root or CAP_SYS_NICE)")
def test_free_run_under_load_with_the_real_time_option_has_no_overrun(tmp_path):
    # The load is ours (two CPU hogs). Work of others on the machine (compilers forking, other
    # test suites) runs kernel sections that a non-PREEMPT_RT kernel does not interrupt even for
    # a SCHED_FIFO thread: measured here, 1.5-4.5 ms stalls at a load average of 7-10. Then the
    # real-time claim cannot be tested, and the test says so instead of passing or failing.
    load1 = os.getloadavg()[0]
    if load1 > 2.5:
        pytest.skip(f"the machine is busy with other work (load average {load1:.1f} on {os.cpu_count()} cores)")
    env = dict(os.environ, RUN_VIZ="0", RUN_DURATION="5", MODE="free-run", VENV_PY=os.environ.get("VENV_PY", sys.executable))
    with cpu_load():
        r = subprocess.run(["scripts/run_scenario.sh", "s4", os.environ.get("FW_BUILD", "build")], cwd=ROOT, env=env,
                           capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    run_dir = os.path.join(ROOT, [l.split(" ", 1)[1] for l in r.stdout.splitlines() if l.startswith("run: ")][-1])
    with open(os.path.join(run_dir, "fw_host.log")) as f:
        log = f.read()
    assert "SCHED_FIFO priority 80" in log and "memory locked" in log, log
    tel = telemetry(os.path.join(run_dir, "fw.lcmlog"))
    assert len(tel) > 4000  # 5 s at 1 kHz
    worst_us = max(t.compute_cycles for t in tel) / 1000.0  # real HAL: nanoseconds
    assert tel[-1].overrun_count == 0, f"{tel[-1].overrun_count} overruns, worst tick {worst_us:.0f} us"
    c = completeness.check_record(os.path.join(run_dir, "fw.lcmlog"))
    assert c.lost == 0 and c.finished, c.line()
    print(f"free-run under load: {len(tel)} ticks, 0 overruns, worst tick {worst_us:.0f} us")
    subprocess.run(["rm", "-rf", run_dir])

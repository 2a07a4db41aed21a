"""replay (tools/replay, C): a run's flight record replays bit-identically with no flag the run
already knew, a record with events cut out names the gap (its own exit status), a changed byte
names the divergence, a damaged event is a corrupt log at its offset, and a what-if writes a
replayable log.

The run is real: fw_host + hostsim (S4, 3 s of sim time) on a private LCM port, fw_host writing
its flight record (report/record.py); the bus is recorded too (lcm-logger) for the bus-log mode."""

import os
import struct
import subprocess
import sys

import pytest

from report import completeness, record

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
# The generated LCM Python types (mk/tools.mk exports LCMTYPES_PY; else $FW_BUILD/lcmtypes/python).
_BUILD = os.path.join(ROOT, os.environ.get("FW_BUILD", "build"))
sys.path.insert(0, os.path.abspath(os.environ.get("LCMTYPES_PY", os.path.join(_BUILD, "lcmtypes", "python"))))
SCEN = os.path.join(ROOT, "data", "scenarios", "s4.ini")
HDR = struct.Struct(">IqqII")  # sync, event number, timestamp, channel length, data length
WRITER_CHANNELS = ("RUN_MANIFEST", "RECORD_STATUS")
RUN_KEY = [None]  # the fixture's record path, for its key  # written by the recorder, not counted in record_seq


def replay_bin():
    build = os.environ.get("FW_BUILD", "build")
    return os.environ.get("REPLAY_BIN", os.path.join(build, "bin", "replay"))


def events(data):
    """[(offset, channel, payload offset, payload length)] parsed from the raw log bytes."""
    out, off = [], 0
    while off < len(data):
        sync, _, _, cl, dl = HDR.unpack_from(data, off)
        assert sync == 0xEDA1DA01, f"test parser: no sync word at {off}"
        ch = data[off + HDR.size: off + HDR.size + cl].decode()
        out.append((off, ch, off + HDR.size + cl, dl))
        off += HDR.size + cl + dl
    return out


def run_replay(*args):
    r = subprocess.run([replay_bin(), *args], capture_output=True, text=True, timeout=120, cwd=ROOT)
    return r.returncode, r.stdout


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    d = str(tmp_path_factory.mktemp("replay"))
    sim_rc, fw_rc, err = record.record(d, 7400 + os.getpid() % 200 * 3, root=ROOT, duration=3.0, bus=True)
    assert sim_rc == 0 and fw_rc == 0, err
    path = os.path.join(d, "fw.lcmlog")
    RUN_KEY[0] = path
    with open(path, "rb") as f:
        data = f.read()
    return d, path, data, events(data)


def damaged(tmp_path, data, pos, value=None, cut=None, remove=None):
    """A copy of the log with the byte at pos changed, cut short at `cut`, or the byte range
    `remove` = (a, b) taken out."""
    b = bytearray(data if cut is None else data[:cut])
    if pos is not None:
        b[pos] = (b[pos] ^ 0x5A) if value is None else value
    if remove is not None:
        del b[remove[0]:remove[1]]
    p = tmp_path / "bad.lcmlog"
    p.write_bytes(bytes(b))
    key = tmp_path / "cell.key"  # the run's key next to the record, as make run leaves it
    if not key.exists():
        key.write_text(open(os.path.join(os.path.dirname(RUN_KEY[0]), "cell.key")).read())
        os.chmod(key, 0o600)
    return str(p)


def nth(evs, channel, n):
    return [e for e in evs if e[1] == channel][n]


def test_replay_of_a_run_directory_needs_no_flag_and_reports_identical_for_every_tick(run_dir):
    d, _, _, evs = run_dir
    rc, out = run_replay(d, "--quiet")
    n_tel = sum(1 for e in evs if e[1] == "FW_TELEMETRY")
    assert n_tel > 2900  # 3 s at 1 kHz
    assert rc == 0, out
    assert out.strip() == f"identical: {n_tel} ticks"


def test_the_record_starts_with_the_manifest_and_ends_with_a_final_status_that_accounts_for_every_event(run_dir):
    from hrc import lcmt_record_status, lcmt_run_manifest
    _, path, data, evs = run_dir
    assert evs[0][1] == "RUN_MANIFEST" and evs[-1][1] == "RECORD_STATUS"
    man = lcmt_run_manifest.decode(data[evs[0][2]:evs[0][2] + evs[0][3]])
    with open(SCEN) as f:
        assert man.scenario_text == f.read()
    assert man.control_period == 0.001 and man.skeleton_source_id == 1 and man.hal == "virtual"
    final = lcmt_record_status.decode(data[evs[-1][2]:evs[-1][2] + evs[-1][3]])
    ring_events = sum(1 for e in evs if e[1] not in WRITER_CHANNELS)
    assert final.why == final.WHY_FINAL and final.dropped_events == 0
    assert final.offered_events == final.queued_events == ring_events
    c = completeness.check_record(path)
    assert c.lost == 0 and c.finished


def test_every_input_is_followed_by_its_verdict(run_dir):
    from hrc import lcmt_input_verdict
    _, _, data, evs = run_dir
    inputs = ("PANDA_STATUS", "HUMAN_SKELETON", "TASK_COMMAND")
    ring = [e for e in evs if e[1] not in WRITER_CHANNELS]
    for i, (_, ch, p, n) in enumerate(ring):
        if ch in inputs:
            assert ring[i + 1][1] == "FW_INPUT_VERDICT", f"ring event {i} ({ch}) is not followed by its verdict"
            v = lcmt_input_verdict.decode(data[ring[i + 1][2]:ring[i + 1][2] + ring[i + 1][3]])
            assert v.input_seq == i and v.record_seq == i + 1 and v.accepted == 1


def test_a_record_with_events_cut_out_is_incomplete_with_the_count_and_the_utimes_of_the_gap(run_dir, tmp_path):
    from hrc import lcmt_input_verdict
    _, _, data, evs = run_dir
    # cut three whole ticks out of the middle: from status 1500 up to status 1503
    a, b = nth(evs, "PANDA_STATUS", 1500)[0], nth(evs, "PANDA_STATUS", 1503)[0]
    cut = [e for e in evs if a <= e[0] < b]
    n_cut = sum(1 for e in cut if e[1] not in WRITER_CHANNELS)
    before = [e for e in evs if e[0] < a and e[1] == "FW_INPUT_VERDICT"][-1]
    after = [e for e in evs if e[0] >= b and e[1] == "FW_INPUT_VERDICT"][0]
    ua = lcmt_input_verdict.decode(data[before[2]:before[2] + before[3]]).utime
    ub = lcmt_input_verdict.decode(data[after[2]:after[2] + after[3]]).utime
    bad = damaged(tmp_path, data, None, remove=(a, b))
    rc, out = run_replay(bad, "--quiet")
    assert rc == 4, out
    assert out.strip() == f"log incomplete: {n_cut} events missing between utime {ua} and {ub}", out
    c = completeness.check_record(bad)
    assert c.lost == n_cut and c.gaps[0].utime_a == ua and c.gaps[0].utime_b == ub


def test_a_record_cut_after_its_last_tick_is_incomplete_not_identical(run_dir, tmp_path):
    _, _, data, evs = run_dir
    off = nth(evs, "PANDA_STATUS", -5)[0]  # whole events, the last ticks and the final status gone
    rc, out = run_replay(damaged(tmp_path, data, None, cut=off), "--quiet")
    assert rc == 4 and "without its final RECORD_STATUS" in out, out


def test_a_changed_byte_in_a_telemetry_value_is_the_first_divergence_named_with_its_offset(run_dir, tmp_path):
    _, _, data, evs = run_dir
    off, _, pay, _ = nth(evs, "FW_TELEMETRY", 500)
    bad = damaged(tmp_path, data, pay + 8 + 16 + 6)  # a byte of the double `t` (after utime, tick)
    rc, out = run_replay(bad, "--quiet")
    assert rc == 1, out
    assert "FW_TELEMETRY.t:" in out and f"recorded event at offset {off};" in out, out


def test_a_changed_joint_angle_in_a_status_names_that_status_as_the_input(run_dir, tmp_path):
    _, _, data, evs = run_dir
    off, _, pay, _ = nth(evs, "PANDA_STATUS", 700)
    bad = damaged(tmp_path, data, pay + 8 + 8 + 4 + 3)  # joint_position[0], a high mantissa byte
    rc, out = run_replay(bad, "--quiet")
    assert rc == 1, out
    assert f"input PANDA_STATUS at offset {off})" in out, out


def test_a_changed_skeleton_byte_is_caught_by_its_verdict_crc_instead_of_accepted(run_dir, tmp_path):
    _, _, data, evs = run_dir
    off, _, pay, dl = nth(evs, "HUMAN_SKELETON", 20)
    rc, out = run_replay(damaged(tmp_path, data, pay + dl // 2), "--quiet")
    assert rc == 1, out
    assert f"FW_INPUT_VERDICT of the input at offset {off}: recorded kind 2 accepted" in out, out
    assert "replayed kind 2 crc" in out, out


@pytest.mark.parametrize("where", ["sync", "eventnum", "fingerprint"])
def test_a_damaged_event_is_a_corrupt_log_reported_at_the_events_offset(run_dir, tmp_path, where):
    _, _, data, evs = run_dir
    off, _, pay, _ = nth(evs, "PANDA_STATUS", 1000)
    pos = {"sync": off + 1, "eventnum": off + 4 + 7, "fingerprint": pay + 2}[where]
    rc, out = run_replay(damaged(tmp_path, data, pos), "--quiet")
    assert rc == 3, out
    assert f"corrupt log: offset {off}:" in out, out


def test_a_truncated_tail_is_a_corrupt_log_reported_at_the_cut_events_offset(run_dir, tmp_path):
    _, _, data, evs = run_dir
    off, _, pay, dl = evs[-3]
    rc, out = run_replay(damaged(tmp_path, data, None, cut=pay + dl // 2), "--quiet")
    assert rc == 3, out
    assert f"corrupt log: offset {off}: truncated event" in out, out


def test_what_if_writes_the_recorded_inputs_and_new_outputs_that_replay_identically(run_dir, tmp_path):
    _, path, data, evs = run_dir
    other = os.path.join(ROOT, "data", "scenarios", "s3.ini")
    new = str(tmp_path / "whatif.lcmlog")
    rc, out = run_replay(path, "--scenario", other, "--what-if", "--out", new, "--quiet")
    assert rc == 0, out
    with open(new, "rb") as f:
        ndata = f.read()
    nevs = events(ndata)
    inputs = lambda d, es: [d[p:p + n] for _, c, p, n in es if c in ("PANDA_STATUS", "HUMAN_SKELETON")]
    assert inputs(ndata, nevs) == inputs(data, evs)
    from hrc import lcmt_fw_telemetry
    tels = [lcmt_fw_telemetry.decode(ndata[p:p + n]) for _, c, p, n in nevs if c == "FW_TELEMETRY"]
    assert len(tels) == sum(1 for e in evs if e[1] == "FW_TELEMETRY")
    assert {t.scenario for t in tels} == {3}
    # the what-if log is a bus-style log: it replays with s3, and differs with s4
    key = os.path.join(os.path.dirname(path), "cell.key")
    rc_cmp, _ = run_replay("--log", new, "--scenario", SCEN, "--key", key, "--quiet")
    assert rc_cmp == 1
    rc2, out2 = run_replay("--log", new, "--scenario", other, "--key", key, "--quiet")
    assert rc2 == 0 and out2.startswith("identical:"), out2


def test_the_bus_log_replays_from_its_manifest_and_a_gap_is_incomplete_never_a_divergence(run_dir):
    d, _, _, _ = run_dir
    bus = os.path.join(d, "run.lcmlog")
    rc, out = run_replay("--log", bus, "--quiet")
    c = completeness.check_bus(bus)
    # lcm-logger may drop datagrams on a loaded machine: then replay and the checker agree on it
    if c.lost == 0:
        assert rc == 0 and out.startswith("identical:"), out
    else:
        assert rc == 4 and out.startswith("log incomplete:"), out


def test_bad_arguments_exit_2_with_one_line_and_help_exits_0():
    rc, out = run_replay("--help")
    assert rc == 0 and "--what-if" in out
    r = subprocess.run([replay_bin(), "--log", "/nonexistent.lcmlog"], capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and r.stderr.startswith("replay: error:")


@pytest.mark.parametrize("channel,n", [("PANDA_STATUS", 1), ("PANDA_COMMAND", 1), ("PANDA_STATUS", 5)])
def test_a_datagram_the_bus_logger_dropped_is_incomplete_never_a_divergence(run_dir, tmp_path, channel, n):
    """lcm-logger drops datagrams on a loaded machine and numbers what it wrote without a hole: a
    bus log that lacks a status (the tick around it then looks like fw_host's own tick) or a
    command is incomplete, counted, and nothing near the gap is reported as a divergence."""
    import lcm
    _, path, _, _ = run_dir
    full = str(tmp_path / "bus_full.lcmlog")  # a complete bus-style log: the what-if on the run's own scenario
    rc, out = run_replay(path, "--scenario", SCEN, "--what-if", "--out", full, "--quiet")
    assert rc == 0, out
    key = os.path.join(os.path.dirname(path), "cell.key")
    rc, out = run_replay("--log", full, "--scenario", SCEN, "--key", key, "--quiet")
    assert rc == 0 and out.startswith("identical:"), out
    dropped = str(tmp_path / "bus_dropped.lcmlog")
    src, dst = lcm.EventLog(full, "r"), lcm.EventLog(dropped, "w", overwrite=True)
    k = cut = 0
    for ev in src:
        if ev.channel == channel:
            k += 1
            if 1200 <= k < 1200 + n:  # mid-run, in S4's motion
                cut += 1
                continue
        dst.write_event(ev.timestamp, ev.channel, ev.data)  # renumbered, as lcm-logger numbers
    dst.close()
    assert cut == n
    rc, out = run_replay("--log", dropped, "--scenario", SCEN, "--key", key, "--quiet")
    assert rc == 4, out
    assert out.startswith(f"log incomplete: {n} events missing between utime"), out
    assert completeness.check_bus(dropped).lost == n

"""fw_host's protected safety inputs against every IEC 61784-3 error class and an attacker on the
bus (firmware/port/host/fw_host/fwh_core.h): each bad frame is caught, counted against itself
(never against the genuine frames around it), a single bad frame never stops the cell, a lost
stream ends in FAULT with a decelerating command, and a forged "nobody is here" stream with a
valid CRC cannot release a HOLD. Loopback only: fw_host with a fake robot in lockstep."""

import os
import subprocess

import pytest

from cellrig import FAR, MODE, Q0, Rig, person_near, skeleton, status, task, write_key
from hil import BUILD, ROOT

FRAME_TICKS = 33  # a 30 Hz tracker at a 1 kHz tick


@pytest.fixture
def key(tmp_path):
    path = str(tmp_path / "cell.key")
    return path, write_key(path)


def clean_run(rig, key_bytes, ticks, seq0=0, joints=FAR):
    """Genuine frames every FRAME_TICKS; returns the last seq sent."""
    seq = seq0
    for _ in range(ticks):
        frame = None
        if rig.k % FRAME_TICKS == 0:
            seq += 1
            frame = skeleton(seq, rig.k * 1000, key=key_bytes, joints=joints)
        rig.tick(frame)
    return seq


def modes(rig):
    return [m.mode for m in rig.tel]


# one bad frame of each class, sent between two genuine frames: (name, reason counted, builder of
# the frame from the time now [us], the last genuine seq and the last genuine frame)
def _corrupted(k_us, seq, kb):
    b = bytearray(skeleton(seq + 1, k_us, key=kb))
    b[60] ^= 0x10
    return bytes(b)


BAD_FRAMES = [
    ("corruption", "crc", lambda k, s, kb, last: _corrupted(k, s, kb)),
    ("repetition", "repeated", lambda k, s, kb, last: last),
    ("incorrect sequence", "reordered", lambda k, s, kb, last: skeleton(s - 1, k, key=kb)),
    ("delay", "late", lambda k, s, kb, last: skeleton(s + 1, k - 500_000, key=kb)),
    ("delay (stamped in the future)", "future", lambda k, s, kb, last: skeleton(s + 1, k + 200_000, key=kb)),
    ("insertion (valid tag)", "seq_jump", lambda k, s, kb, last: skeleton(s + 1000, k, key=kb)),
    ("insertion (no tag)", "auth", lambda k, s, kb, last: skeleton(s + 1, k, key=None)),
    ("masquerade (another key)", "auth", lambda k, s, kb, last: skeleton(s + 1, k, key=os.urandom(32))),
    ("masquerade (another source)", "foreign", lambda k, s, kb, last: skeleton(s + 1, k, key=kb, source=9)),
    ("addressing (another cell)", "address", lambda k, s, kb, last: skeleton(s + 1, k, key=kb, cell=2)),
]


# verifies: REQ-BC-001
def test_every_error_class_is_caught_counted_against_the_bad_frame_and_never_stops_the_cell(tmp_path, key):
    path, kb = key
    rig = Rig(tmp_path, key=path)
    seq = clean_run(rig, kb, 400)
    assert rig.tel[-1].mode in (MODE["TRACK"], MODE["CAUTION"], MODE["RECOVERY"]), modes(rig)[-5:]
    genuine = seq
    last_good = skeleton(seq, (rig.k - 1) // FRAME_TICKS * FRAME_TICKS * 1000, key=kb)
    expected = {}
    for name, reason, build in BAD_FRAMES:
        # the bad frame, then the next genuine one at its own time: the stream keeps flowing
        rig.tick(build(rig.k * 1000, seq, kb, last_good))
        for _ in range(FRAME_TICKS - 1):
            rig.tick()
        seq += 1
        genuine += 1
        last_good = skeleton(seq, rig.k * 1000, key=kb)
        rig.tick(last_good)
        expected[reason] = expected.get(reason, 0) + 1
    for _ in range(50):
        rig.tick()
    assert MODE["FAULT"] not in modes(rig), "a single bad frame must not stop the cell"
    c = rig.counters()
    for reason, n in expected.items():
        assert c[reason] == n, (reason, c)
    # every genuine frame was accepted: none was charged for an injected one
    assert c["accepted"] == genuine, c
    assert sum(v for k, v in c.items() if k != "accepted") == sum(expected.values()), c


def test_loss_of_the_stream_faults_within_lat_thr_and_the_command_decelerates_to_rest(tmp_path, key):
    path, kb = key
    rig = Rig(tmp_path, key=path)
    clean_run(rig, kb, 400)
    t_last = (rig.k - 1) // FRAME_TICKS * FRAME_TICKS * 1e-3  # time of the last genuine frame [s]
    for _ in range(300):  # the tracker goes silent
        rig.tick()
    faults = [m for m in rig.tel if m.mode == MODE["FAULT"]]
    assert faults, "a lost stream must end in FAULT"
    assert 0.0 < faults[0].t - t_last <= 0.1 + 0.002  # LAT_THR = 0.1 s
    after = [c for c in rig.cmd if c.utime >= faults[0].utime]
    speeds = [max(abs(v) for v in c.joint_velocity) for c in after]
    assert all(b <= a + 1e-12 for a, b in zip(speeds, speeds[1:]))
    assert speeds[-1] == 0.0
    rig.stop()


def test_a_source_that_restarts_its_sequence_resynchronises_after_three_frames(tmp_path, key):
    path, kb = key
    rig = Rig(tmp_path, key=path)
    clean_run(rig, kb, 300)
    seq = 5000  # the tracker restarted elsewhere in its numbering
    for i in range(3):
        rig.tick(skeleton(seq + i, rig.k * 1000, key=kb))
        for _ in range(FRAME_TICKS - 1):
            rig.tick()
    rig.tick(skeleton(seq + 3, rig.k * 1000, key=kb))
    c = rig.counters()
    assert c["seq_jump"] == 2 and c["accepted"] >= 1 + 300 // FRAME_TICKS + 1, c


# verifies: REQ-BC-002
def test_a_forged_nobody_here_stream_interleaved_with_the_genuine_one_cannot_release_a_hold(tmp_path, key):
    """The probe that released a HOLD with CRC-only protection: after every genuine frame N (the
    wrist 0.1 m from the TCP) a second sender sends N + 1 with the same source and a valid CRC
    (the person 1.5 m away). With the tag the forged frames are rejected as AUTH and the hold
    stays; without it (--insecure-no-auth) the same attack releases the hold and the arm moves."""
    released = {}
    for mode in ("auth", "insecure"):
        path, kb = key if mode == "auth" else (None, None)
        rig = Rig(tmp_path, key=path)
        rig.tick()
        near = person_near(rig.tel[-1].p_W_tcp, offset=(0.0, -0.1, 0.0))
        seq = 0
        for _ in range(200):  # the person is there: HOLD
            if rig.k % FRAME_TICKS == 0:
                seq += 1
                rig.tick(skeleton(seq, rig.k * 1000, key=kb, joints=near))
            else:
                rig.tick()
        assert rig.tel[-1].mode == MODE["HOLD"], modes(rig)[-3:]
        q_hold = list(rig.q)
        n_hold = len(rig.tel)
        n_forged = 0
        for _ in range(2000):  # 2 s of attack
            if rig.k % FRAME_TICKS == 0:
                seq += 1
                genuine = skeleton(seq, rig.k * 1000, key=kb, joints=near)
                forged = skeleton(seq + 1, rig.k * 1000, key=None, joints=FAR)  # valid CRC, no tag
                rig.tick([genuine, forged])
                n_forged += 1
            else:
                rig.tick()
        after = modes(rig)[n_hold:]
        moved = max(abs(a - b) for a, b in zip(rig.q, q_hold))
        released[mode] = (MODE["RECOVERY"] in after or MODE["TRACK"] in after, moved)
        c = rig.counters()
        if mode == "auth":
            assert c["auth"] == n_forged and c["accepted"] == seq, c  # every forged frame charged, every genuine one in
            assert c["repeated"] == 0, c  # the genuine frames were never charged
    assert released["auth"] == (False, 0.0), released
    assert released["insecure"][0] and released["insecure"][1] > 1e-3, released  # the check can fail


def test_a_status_from_another_robot_clock_is_refused_and_the_genuine_stream_goes_on(tmp_path, key):
    path, kb = key
    rig = Rig(tmp_path, key=path)
    clean_run(rig, kb, 100)
    # another sender playing the robot: the next utime, but its own robot clock
    rig.tick(status_bytes=status(rig.k, rig.q, robot_clock_offset_us=5_000_000), expect_answer=False)
    rig.k -= 1  # the genuine robot sends the same step
    rig.tick()
    clean_run(rig, kb, 50, seq0=100 // FRAME_TICKS + 1)
    _, text = rig.stop()
    assert "status accepted" in text
    import re
    m = re.search(r"status accepted (\d+), rejected.* source_change (\d+)", text)
    assert m and int(m.group(2)) == 1 and int(m.group(1)) == 151, text


def test_task_commands_are_guarded_like_skeletons(tmp_path, key):
    path, kb = key
    rig = Rig(tmp_path, key=path)
    clean_run(rig, kb, 50)
    rig.publish("TASK_COMMAND", task(1, rig.k * 1000, 0, key=None))          # unsigned: auth
    rig.publish("TASK_COMMAND", task(2, rig.k * 1000, 0, key=kb, cell=7))    # another cell: address
    rig.publish("TASK_COMMAND", task(3, rig.k * 1000, 0, key=kb))            # keep-alive: accepted
    rig.publish("TASK_COMMAND", task(3, rig.k * 1000, 0, key=kb))            # repeated
    clean_run(rig, kb, 5, seq0=50 // FRAME_TICKS + 1)
    c = rig.counters("task")
    assert (c["accepted"], c["auth"], c["address"], c["repeated"]) == (1, 1, 1, 1), c


def run_fw_host(*args):
    return subprocess.run([os.path.join(BUILD, "bin", "fw_host"), "--scenario", "data/scenarios/s4.ini",
                           "--startup-timeout", "0.2", *args], cwd=ROOT, capture_output=True, text=True, timeout=30)


# verifies: REQ-BC-003
def test_fw_host_refuses_to_start_without_a_key_or_with_a_key_others_can_read(tmp_path):
    r = run_fw_host()
    assert r.returncode == 2 and "--key FILE is required" in r.stderr, r.stderr
    p = tmp_path / "open.key"
    write_key(str(p))
    os.chmod(p, 0o644)
    r = run_fw_host("--key", str(p))
    assert r.returncode == 2 and "readable by others (mode 644)" in r.stderr, r.stderr
    bad = tmp_path / "bad.key"
    write_key(str(bad))
    bad.write_text("xyz\n")
    os.chmod(bad, 0o600)
    r = run_fw_host("--key", str(bad))
    assert r.returncode == 2 and "64 hexadecimal digits" in r.stderr, r.stderr
    r = run_fw_host("--insecure-no-auth")
    assert "NOT authenticated" in r.stderr, r.stderr  # the development flag is stated


# verifies: REQ-BC-003
def test_a_run_without_authentication_says_so_in_the_summary_the_report_and_the_manifest(tmp_path):
    import json
    import sys
    rec = str(tmp_path / "fw.lcmlog")
    rig = Rig(tmp_path, key=None, record=rec)
    clean_run(rig, None, 100)
    rig.stop()
    env = dict(os.environ, MPLBACKEND="Agg", PYTHONPATH=os.pathsep.join(sys.path))
    r = subprocess.run([sys.executable, "-m", "report", rec, "--out", str(tmp_path / "rep"), "--quiet"], env=env,
                       cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip().endswith("auth=OFF(--insecure-no-auth)"), r.stdout
    assert "SAFETY INPUTS NOT AUTHENTICATED" in open(tmp_path / "rep" / "report.md").read()
    man = json.load(open(tmp_path / "rep" / "manifest.json"))
    assert man["run_manifest"]["auth"] == "none (--insecure-no-auth)"


def test_an_operator_stop_over_the_bus_brings_the_arm_to_rest_until_a_new_goal(tmp_path, key):
    from hrc import lcmt_fw_telemetry, lcmt_task_command
    path, kb = key
    rig = Rig(tmp_path, key=path)
    seq = clean_run(rig, kb, 1500)  # the S4 move is under way (the person is far)
    speed = lambda: max(abs(v) for v in rig.cmd[-1].joint_velocity)
    assert speed() > 0.01
    rig.publish("TASK_COMMAND", task(1, rig.k * 1000, lcmt_task_command.COMMAND_STOP, key=kb))
    seq = clean_run(rig, kb, 1000, seq0=seq)
    stopped = lcmt_fw_telemetry.MON_TASK_STOPPED
    assert all(t.monitor_flags & stopped for t in rig.tel[-900:])
    assert speed() < 1e-4 and not rig.tel[-1].completed
    # a new goal ends the stop: the arm moves again
    rig.publish("TASK_COMMAND", task(2, rig.k * 1000, lcmt_task_command.COMMAND_START, key=kb, goal=(0.45, -0.25, 1.15)))
    clean_run(rig, kb, 500, seq0=seq)
    assert not rig.tel[-1].monitor_flags & stopped
    assert max(max(abs(v) for v in c.joint_velocity) for c in rig.cmd[-400:]) > 0.01
    c = rig.counters("task")
    assert c["accepted"] == 2 and c["unsupported"] == 0, c

"""fw_host's protected safety inputs (issue 7, IEC 61784-3 black-channel measures): corrupted,
repeated, reordered, delayed and foreign HUMAN_SKELETON messages are rejected and counted; a
stream of them ends in FAULT with a decelerating command, never in motion; so does a stopped
PANDA_STATUS stream."""

import os
import re
import struct
import subprocess
import time
import zlib

import pytest

from hil import BUILD, ROOT, url

import lcm  # noqa: E402
from drake import lcmt_panda_command, lcmt_panda_status  # noqa: E402
from hrc import lcmt_fw_telemetry, lcmt_human_skeleton  # noqa: E402
from hrc_channels import FW_TELEMETRY, HUMAN_SKELETON, PANDA_COMMAND, PANDA_STATUS  # noqa: E402
from panda_facts import CAUSE_STALE, MODE_FAULT, Q_READY  # noqa: E402

Q0 = list(Q_READY)
FAULT = MODE_FAULT


def skeleton(seq, t_us, source=1, valid=True):
    m = lcmt_human_skeleton()
    m.utime = t_us
    m.seq = seq
    m.source_id = source
    m.sensor_utime = t_us
    # a person standing well away from the robot (1.5 m), all joints tracked
    base = [(0.45, -1.5, 0.95), (0.45, -1.5, 1.42), (0.45, -1.5, 1.62), (0.25, -1.5, 1.42), (0.25, -1.45, 1.12),
            (0.25, -1.4, 0.87), (0.65, -1.5, 1.42), (0.65, -1.45, 1.12), (0.65, -1.4, 0.87), (0.45, -1.5, 1.10),
            (0.45, -1.5, 1.35)]
    m.p_W = [list(p) for p in base]
    m.joint_valid = [1] * 11
    m.valid = 1 if valid else 0
    m.crc32 = 0
    data = bytearray(m.encode())
    crc = zlib.crc32(bytes(data[:-4])) & 0xFFFFFFFF  # CRC-32/IEEE, as fw_crc32_update
    data[-4:] = struct.pack(">I", crc)
    return bytes(data)


def status(k, q):
    s = lcmt_panda_status()
    s.utime = k * 1000
    s.num_joints = 7
    s.joint_position = list(q)
    s.joint_velocity = [0.0] * 7
    for f in ("joint_position_desired", "joint_velocity_desired", "joint_acceleration_desired", "joint_torque",
              "joint_torque_desired", "joint_torque_external"):
        setattr(s, f, [0.0] * 7)
    s.robot_mode = 2
    s.robot_utime = s.utime
    s.control_mode = 1
    return s.encode()


class Rig:
    """fw_host plus a fake robot that answers in lockstep."""

    def __init__(self, tmp):
        self.u = url()
        self.lc = lcm.LCM(self.u)
        self.tel = []
        self.cmd = []
        self.lc.subscribe(FW_TELEMETRY, lambda c, d: self.tel.append(lcmt_fw_telemetry.decode(d)))
        self.lc.subscribe(PANDA_COMMAND, lambda c, d: self.cmd.append(lcmt_panda_command.decode(d)))
        self.err = open(os.path.join(str(tmp), "fw_host.err"), "w+")
        self.p = subprocess.Popen([os.path.join(BUILD, "bin", "fw_host"), "--scenario", "data/scenarios/s4.ini",
                                   "--lcm-url", self.u, "--status-timeout", "0.05"], cwd=ROOT, stderr=self.err)
        time.sleep(0.4)
        self.q = list(Q0)

    def tick(self, k, skel=None):
        if skel is not None:
            self.lc.publish(HUMAN_SKELETON, skel)
        n = len(self.cmd)
        self.lc.publish(PANDA_STATUS, status(k, self.q))
        deadline = time.time() + 2.0
        while len(self.cmd) == n and time.time() < deadline:
            self.lc.handle_timeout(50)
        assert len(self.cmd) > n, f"no PANDA_COMMAND for tick {k}"
        self.q = list(self.cmd[-1].joint_position)  # an ideal position servo

    def drain(self, seconds):
        end = time.time() + seconds
        while time.time() < end:
            self.lc.handle_timeout(20)

    def counters(self):
        self.p.terminate()
        self.p.wait(timeout=10)
        self.err.seek(0)
        text = self.err.read()
        m = re.search(r"skeleton accepted (\d+), rejected crc (\d+) malformed (\d+) foreign (\d+) repeated (\d+) "
                      r"reordered (\d+) late (\d+)", text)
        assert m, text
        return dict(zip(["accepted", "crc", "malformed", "foreign", "repeated", "reordered", "late"],
                        map(int, m.groups())))


def test_each_bad_skeleton_is_rejected_and_counted_and_a_stream_of_them_faults(tmp_path):
    rig = Rig(tmp_path)
    seq = 0
    last_good = None
    for k in range(400):  # 0.4 s of clean 30 Hz frames
        skel = None
        if k % 33 == 0:
            seq += 1
            last_good = skeleton(seq, k * 1000)
            skel = last_good
        rig.tick(k, skel)
    assert rig.tel[-1].mode in (1, 2, 4)  # moving (TRACK / CAUTION / RECOVERY)
    bad = bytearray(skeleton(seq + 1, 400 * 1000))
    bad[40] ^= 0x01                                                # corrupted
    rig.tick(400, bytes(bad))
    rig.tick(401, last_good)                                       # repeated (same seq)
    rig.tick(402, skeleton(seq - 1, 401 * 1000))                   # reordered (older seq)
    rig.tick(403, skeleton(seq + 2, 403 * 1000, source=9))         # foreign source
    rig.tick(404, skeleton(seq + 3, 404 * 1000 - 500000))          # delayed by 0.5 s > LAT_THR
    k = 405
    while k < 700:                                                 # only bad frames from now on
        rig.tick(k, bytes(bad) if k % 33 == 0 else None)
        k += 1
    faults = [m for m in rig.tel if m.mode == FAULT]
    assert faults, "the stream of rejected frames must end in FAULT"
    first = faults[0]
    assert first.cause == CAUSE_STALE
    # FAULT came when the last good frame (t = 396 ms) became older than LAT_THR (100 ms)
    assert 0.0 < first.t - 0.396 <= 0.1 + 0.002
    # never in motion: after the fault the command only decelerates, to rest
    after = [c for c in rig.cmd if c.utime >= first.utime]
    speeds = [max(abs(v) for v in c.joint_velocity) for c in after]
    assert all(b <= a + 1e-12 for a, b in zip(speeds, speeds[1:]))
    assert speeds[-1] == 0.0
    c = rig.counters()
    print(c)
    assert c["crc"] >= 1 and c["repeated"] == 1 and c["reordered"] == 1 and c["foreign"] == 1 and c["late"] == 1


def test_a_stopped_status_stream_faults_and_commands_a_hold(tmp_path):
    rig = Rig(tmp_path)
    for k in range(300):
        rig.tick(k, skeleton(k // 33 + 1, k * 1000) if k % 33 == 0 else None)
    n = len(rig.tel)
    rig.drain(0.6)  # the robot goes silent: fw_host ticks on its own clock
    own = rig.tel[n:]
    assert len(own) > 100
    assert any(m.mode == FAULT for m in own)
    assert max(abs(v) for v in rig.cmd[-1].joint_velocity) == 0.0
    rig.counters()

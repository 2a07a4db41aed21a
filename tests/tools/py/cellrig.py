"""A test rig for fw_host on a private loopback LCM port: the cell's key, protected safety inputs
built the way a tracker or an attacker would (CRC-32 always; an HMAC-SHA256 tag with whatever key
the sender has), and a fake robot that answers every command in lockstep (an ideal servo).

The tag and CRC layout is lcmtypes/hrc_auth.h's: [fingerprint][fields][tag 32][crc32 4], the tag
an HMAC-SHA256 over the bytes before it, the CRC-32/IEEE over the bytes before it."""

import hashlib
import hmac
import os
import re
import secrets
import struct
import subprocess
import time
import zlib

from hil import BUILD, ROOT, url

import lcm  # noqa: E402
from drake import lcmt_panda_command, lcmt_panda_status  # noqa: E402
from hrc import lcmt_fw_telemetry, lcmt_human_skeleton, lcmt_task_command  # noqa: E402

Q0 = [0.0, -0.785398163, 0.0, -2.35619449, 0.0, 1.57079633, 0.785398163]
MODE = {"INIT": 0, "TRACK": 1, "CAUTION": 2, "HOLD": 3, "RECOVERY": 4, "FAULT": 5}
TAG, CRC = 32, 4


def write_key(path, key=None):
    """A key file as make run writes it: 64 hex digits, mode 600. Returns the key bytes."""
    key = key or secrets.token_bytes(32)
    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
    with os.fdopen(fd, "w") as f:
        f.write(key.hex() + "\n")
    return key


def protect(data, key=None):
    """Tag (with key; zeros without) and CRC, as a sender would. Returns the bytes."""
    b = bytearray(data)
    covered = len(b) - TAG - CRC
    b[covered:covered + TAG] = hmac.new(key, bytes(b[:covered]), hashlib.sha256).digest() if key else bytes(TAG)
    b[-CRC:] = struct.pack(">I", zlib.crc32(bytes(b[:-CRC])) & 0xFFFFFFFF)
    return bytes(b)


def person_near(p, offset=(0.0, 0.0, 0.0)):
    """A standing person whose right wrist is at p + offset [m, W] (arm stretched along +y toward
    it), every bone of plausible length."""
    x, y, z = (p[i] + offset[i] for i in range(3))
    sh = y - 0.55
    return [(x - 0.2, sh, z - 0.5),   # HC
            (x - 0.2, sh, z),         # SC
            (x - 0.2, sh, z + 0.25),  # HEAD
            (x - 0.4, sh, z),         # LS
            (x - 0.4, sh, z - 0.3),   # LE
            (x - 0.4, sh, z - 0.55),  # LW
            (x, sh, z),               # RS
            (x, y - 0.27, z),         # RE
            (x, y, z),                # RW
            (x - 0.2, sh, z - 0.35),  # ABD
            (x - 0.2, sh, z - 0.1)]   # SPINE


FAR = [(0.45, -1.5, 0.95), (0.45, -1.5, 1.42), (0.45, -1.5, 1.62), (0.25, -1.5, 1.42), (0.25, -1.45, 1.12),
       (0.25, -1.4, 0.87), (0.65, -1.5, 1.42), (0.65, -1.45, 1.12), (0.65, -1.4, 0.87), (0.45, -1.5, 1.10),
       (0.45, -1.5, 1.35)]  # a person 1.5 m away, all joints tracked


def skeleton(seq, t_us, key=None, source=1, cell=1, joints=FAR, valid=True):
    m = lcmt_human_skeleton()
    m.utime = t_us
    m.seq = seq
    m.source_id = source
    m.cell_id = cell
    m.sensor_utime = t_us
    m.p_W = [list(p) for p in joints]
    m.joint_valid = [1] * 11
    m.valid = 1 if valid else 0
    m.auth_tag = [0] * TAG
    m.crc32 = 0
    return protect(m.encode(), key)


def task(seq, t_us, command, key=None, source=2, cell=1, goal=(0.45, -0.2, 1.1)):
    m = lcmt_task_command()
    m.utime = t_us
    m.seq = seq
    m.source_id = source
    m.cell_id = cell
    m.command = command
    m.time_law = m.LAW_LSPB
    m.p_W_goal = list(goal)
    m.quat_W_goal = [1.0, 0.0, 0.0, 0.0]
    m.orientation_valid = 0
    m.v_max = 0.0
    m.a_max = 0.0
    m.auth_tag = [0] * TAG
    m.crc32 = 0
    return protect(m.encode(), key)


def status(k, q, robot_clock_offset_us=0, control_mode=1):
    s = lcmt_panda_status()
    s.utime = k * 1000
    s.num_joints = 7
    s.joint_position = list(q)
    s.joint_velocity = [0.0] * 7
    for f in ("joint_position_desired", "joint_velocity_desired", "joint_acceleration_desired", "joint_torque",
              "joint_torque_desired", "joint_torque_external"):
        setattr(s, f, [0.0] * 7)
    s.control_command_success_rate = 1.0
    s.robot_mode = 2
    s.robot_utime = s.utime + robot_clock_offset_us
    s.control_mode = control_mode
    return s.encode()


class Rig:
    """fw_host (S4) plus a fake robot that answers in lockstep. key: path of the key file, or
    None for --insecure-no-auth. record: path of the flight record, or None.

    The robot is this Python process: a scheduler or GC pause of tens of ms on a busy machine is
    not a lost robot, so fw_host's status timeout is 5 s (its own ticks would add ticks the test
    did not send and, over a few pauses, end in the robot-timeout FAULT)."""

    def __init__(self, tmp, key=None, extra=(), scenario="data/scenarios/s4.ini", record=None):
        self.u = url()
        self.lc = lcm.LCM(self.u)
        self.tel = []
        self.cmd = []
        self.lc.subscribe("FW_TELEMETRY", lambda c, d: self.tel.append(lcmt_fw_telemetry.decode(d)))
        self.lc.subscribe("PANDA_COMMAND", lambda c, d: self.cmd.append(lcmt_panda_command.decode(d)))
        self.err = open(os.path.join(str(tmp), f"fw_host-{time.monotonic_ns()}.err"), "w+")
        args = ["--key", key] if key else ["--insecure-no-auth"]
        if record:
            args += ["--record", record]
        self.p = subprocess.Popen([os.path.join(BUILD, "bin", "fw_host"), "--scenario", scenario, "--lcm-url", self.u,
                                   "--status-timeout", "5", *args, *extra], cwd=ROOT, stderr=self.err)
        time.sleep(0.4)
        self.q = list(Q0)
        self.k = 0

    def publish(self, channel, data):
        self.lc.publish(channel, data)

    def tick(self, skel=None, status_bytes=None, expect_answer=True):
        """One status (after the given skeleton frames); waits for fw_host's command."""
        for s in ([skel] if isinstance(skel, bytes) else (skel or [])):
            self.lc.publish("HUMAN_SKELETON", s)
        n, n_tel = len(self.cmd), len(self.tel)
        self.lc.publish("PANDA_STATUS", status_bytes or status(self.k, self.q))
        deadline = time.time() + (2.0 if expect_answer else 0.2)
        while (len(self.cmd) == n or len(self.tel) == n_tel) and time.time() < deadline:
            self.lc.handle_timeout(20)
        if expect_answer:
            assert len(self.cmd) > n, f"no PANDA_COMMAND for tick {self.k}"
            self.q = list(self.cmd[-1].joint_position)  # an ideal position servo
        self.k += 1

    def drain(self, seconds):
        end = time.time() + seconds
        while time.time() < end:
            self.lc.handle_timeout(20)

    def stop(self):
        """Terminate fw_host; returns (exit status, its stderr)."""
        self.p.terminate()
        rc = self.p.wait(timeout=10)
        self.err.seek(0)
        return rc, self.err.read()

    def counters(self, kind="skeleton"):
        """{reason: count} of one input kind from fw_host's exit line."""
        _, text = self.stop()
        m = re.search(kind + r" accepted (\d+), rejected((?: [a-z_]+ \d+)+)", text)
        assert m, text
        out = {"accepted": int(m.group(1))}
        for name, n in re.findall(r"([a-z_]+) (\d+)", m.group(2)):
            out[name] = int(n)
        return out

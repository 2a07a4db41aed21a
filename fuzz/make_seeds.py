#!/usr/bin/env python3
"""fuzz/make_seeds.py - writes the generated seed inputs of fuzz/corpus/ (committed; run again
only to change them): real LCM encodings of PANDA_STATUS, HUMAN_SKELETON and TASK_COMMAND
(signed with the harnesses' test key 00 01 .. 1f, the layout of lcmtypes/hrc_auth.h), a short
LCM log of them, fwcli request lines, and scripts for the structure-aware harnesses. The file
seeds (scenarios, traces, cell.json, importer samples) are copies of committed data: see
fuzz/results.md.

    PYTHONPATH=build/lcmtypes/python build/venv/bin/python fuzz/make_seeds.py
"""
import hashlib
import hmac
import os
import struct
import sys
import zlib

from drake import lcmt_panda_status
from hrc import lcmt_human_skeleton, lcmt_task_command
import lcm

ROOT = os.path.dirname(os.path.abspath(__file__))
KEY = bytes(range(32))
TAG, CRC = 32, 4
Q_READY = [0.0, -0.785398163, 0.0, -2.35619449, 0.0, 1.57079633, 0.785398163]


def protect(b, key=KEY):
    b = bytearray(b)
    covered = len(b) - TAG - CRC
    b[covered:covered + TAG] = hmac.new(key, bytes(b[:covered]), hashlib.sha256).digest()
    b[-CRC:] = struct.pack(">I", zlib.crc32(bytes(b[:-CRC])) & 0xFFFFFFFF)
    return bytes(b)


def status(utime, q=Q_READY):
    m = lcmt_panda_status()
    m.utime = utime
    m.num_joints = 7
    m.joint_position = list(q)
    m.joint_position_desired = list(q)
    m.joint_velocity = [0.0] * 7
    m.joint_velocity_desired = [0.0] * 7
    m.joint_acceleration_desired = [0.0] * 7
    m.joint_torque = [0.0] * 7
    m.joint_torque_desired = [0.0] * 7
    m.joint_torque_external = [0.0] * 7
    m.control_command_success_rate = 1.0
    m.robot_mode = 2
    m.robot_utime = utime + 5000000
    m.control_mode = 1
    return m.encode()


def skeleton(seq, utime, sensor_utime, y=-0.8):
    m = lcmt_human_skeleton()
    m.utime = utime
    m.seq = seq
    m.source_id = 1
    m.cell_id = 1
    m.sensor_utime = sensor_utime
    m.p_W = [[0.3, y, 1.0 + 0.05 * j] for j in range(11)]
    m.joint_valid = [1] * 11
    m.valid = 1
    m.auth_tag = [0] * 32
    m.crc32 = 0
    return protect(m.encode())


def task(seq, utime, goal=(0.468, -0.36, 1.3)):
    m = lcmt_task_command()
    m.utime = utime
    m.seq = seq
    m.source_id = 2
    m.cell_id = 1
    m.command = 1
    m.time_law = 2
    m.p_W_goal = list(goal)
    m.quat_W_goal = [1.0, 0.0, 0.0, 0.0]
    m.orientation_valid = 0
    m.v_max = 0.35
    m.a_max = 1.2
    m.auth_tag = [0] * 32
    m.crc32 = 0
    return protect(m.encode())


def write(target, name, data):
    d = os.path.join(ROOT, "corpus", target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


def raw_record(kind, flags, msg):
    return bytes([kind, flags]) + struct.pack(">H", len(msg)) + msg


def main():
    # fwh_raw: records [kind][flags][len][bytes]: 0 status, 1 skeleton, 2 task
    t0 = 1000000
    write("fwh_raw", "status_skeleton_task", raw_record(0, 0, status(t0)) + raw_record(1, 0, skeleton(1, t0, t0 - 20000))
          + raw_record(2, 0, task(1, t0)) + raw_record(0, 0, status(t0 + 1000)))
    write("fwh_raw", "stream", b"".join(raw_record(0, 0, status(t0 + 1000 * k)) + raw_record(1, 0, skeleton(k + 1, t0, t0 + 1000 * k - 20000))
                                         for k in range(6)))
    write("fwh_raw", "resign_garbage", raw_record(1, 2, bytes(range(200))) + raw_record(2, 1, bytes(120)))
    # replay_log: a short log as fw_host's flight record would hold
    path = os.path.join(ROOT, "corpus", "replay_log", "inputs.lcmlog")
    os.makedirs(os.path.dirname(path), exist_ok=True)
    if os.path.exists(path):
        os.remove(path)
    log = lcm.EventLog(path, "w", overwrite=True)
    for k in range(4):
        log.write_event(t0 + 1000 * k, "PANDA_STATUS", status(t0 + 1000 * k))
        log.write_event(t0 + 1000 * k + 10, "HUMAN_SKELETON", skeleton(k + 1, t0, t0 + 1000 * k - 20000))
    log.write_event(t0 + 5000, "TASK_COMMAND", task(1, t0 + 5000))
    log.write_event(t0 + 5010, "OTHER_CHANNEL", b"x" * 16)
    log.close()
    # fwcli: first byte = command index (FWCLI_COMMANDS order), then JSON lines
    q = "[0,-0.785,0,-2.356,0,1.571,0.785]"
    cli = {
        0: '{"q":%s}\n' % q,
        1: '{"A":[[1,2],[3,4],[5,6]]}\n',
        2: '{"J":[[1,0,0],[0,1,0]],"xdot":[0.1,0.2],"lambda":0.01}\n',
        3: '{"D":0.5,"theta":0,"v_max":0.3,"a_max":1,"w_max":1,"alpha_max":2,"j_max":10,"dt":0.01,"ticks":20}\n',
        4: '{"q":%s,"frame":"base"}\n{"q":%s,"frame":"tool"}\n' % (q, q),
        5: '{"p":[0,0,0],"a":[1,0,0],"b":[1,1,0],"r":0.1}\n{"a1":[0,0,0],"b1":[1,0,0],"r1":0.1,"a2":[0,1,0],"b2":[1,1,0],"r2":0.1}\n',
        6: '{"d_min":[1,1,0.2,0.2,1,1,1],"valid":[1,1,1,1,1,1,1]}\n',
        7: '{"q":%s}\n{}\n' % q,
    }
    for k, text in cli.items():
        write("fwcli", "cmd%d" % k, bytes([k]) + text.encode())
    write("fwcli", "nul_line", bytes([0]) + b"\x00{\"q\":[0,0,0,0,0,0,0]}\n")
    # structure-aware harnesses: a few scripts (the harness reads them front to back)
    write("fwh_struct", "mixed", bytes([0, 0, 0, 0]) + bytes(range(256)) * 2)
    write("fwh_struct", "status_then_skeleton", bytes([0, 0, 0, 0]) + (bytes([0] + [8] * 60) + bytes([1] + [8] * 120)) * 4)
    write("tick", "s4_quiet", bytes([3, 2]) + bytes([0, 3] + [8] * 60) * 30)
    write("tick", "s4_person_near", bytes([3, 2]) + (bytes([4, 3] + [8] * 56 + [1, 0] + [8] * 99)) * 30)
    write("tick", "s1_fault_ack", bytes([0x10, 1]) + (bytes([0x00, 3] + [0] * 56) + bytes([0x10, 3] + [8] * 56)) * 15)
    # warm starts (setup bit 0x20; S3 = 0x20, S1 at 5 ms = 0x28): the robot moves when the script starts
    write("tick", "warm_s3_quiet", bytes([0x20, 2]) + bytes([0, 3] + [8] * 56) * 30)
    write("tick", "warm_s1_5ms_robot_nan", bytes([0x28, 2]) + bytes([0, 3] + [8] * 56) * 5 + bytes([0, 3, 0] + [8] * 55)
          + bytes([0, 3] + [8] * 56) * 20)
    write("tick", "warm_s3_person_near", bytes([0x20, 2]) + bytes([4, 3] + [8] * 56 + [1, 0] + [8] * 99) * 20)
    write("tick", "s5_overrun", bytes([4, 4]) + bytes([0x80, 3, 0, 0, 0, 0, 0, 0x10, 0, 0] + [8] * 56) * 20)
    importer_seeds()
    return 0


def importer_seeds():
    """The importers' seeds: files written by their tests' own helpers (tests/tools/py)."""
    import pathlib
    import numpy as np
    sys.path.insert(0, os.path.join(ROOT, "..", "tests", "tools", "py"))
    import test_import_bvh as tb
    import test_import_k4abt as tk
    import test_import_kinect2 as tc
    for d in ("py_bvh", "py_kinect2", "py_k4abt"):
        os.makedirs(os.path.join(ROOT, "corpus", d), exist_ok=True)
    c = pathlib.Path(ROOT, "corpus")
    tb.write_bvh(c / "py_bvh" / "two_frames.bvh", [[0.0] * tb.NCHAN, [1.0] * tb.NCHAN])
    tc.write_csv(c / "py_kinect2" / "three_rows.csv", [{"t": 0.0}, {"t": 0.033, "blank": "Head"},
                                                       {"t": 0.066, "state": {"WristLeft": "NotTracked"}}])
    tk.write_json(c / "py_k4abt" / "two_frames.json",
                  [tk.frame(1_000_000, [(3, tk.skeleton_mm())]), tk.frame(1_033_333, [(3, tk.skeleton_mm((5, 0, 0)))])])


if __name__ == "__main__":
    sys.exit(main())

"""Azure Kinect Body Tracking JSON -> project trace.

    python -m traces.k4abt IN.json -o OUT.csv [--body-id N] [--absolute-time] [--up -y|y|z]
                           [--yaw-deg D] [--p0 X,Y,Z | --transform FILE] [--map J=NAME] [--quiet]

Input: the k4abt offline processor's JSON,

  {"joint_names": [...optional, 32 names...],
   "frames": [{"timestamp_usec": 33366, "num_bodies": 1,
               "bodies": [{"body_id": 1, "joint_positions": [[x, y, z] x 32], ...}]}, ...]}

joint_positions in millimetres in the depth camera frame (x right, y down, z forward), in
K4ABT_JOINT_* order (or in the order of "joint_names" when the file has it). One body is imported:
--body-id, default the first body of the first frame that has one. A frame without that body, or
with a non-finite (null) coordinate in a needed joint, is an invalid frame. Times must increase;
t starts at 0 at the first frame (unless --absolute-time). The depth frame is y-down: --up -y
(default).
"""

import json
import math
import sys

import numpy as np

from . import align, mapping
from .progress import Progress, add_common, make_parser, run
from .trace_io import write_trace

TOOL = "traces.k4abt"
MM = 0.001  # [m/mm]


def _num(v):
    if v is None:
        return math.nan
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise TypeError
    return float(v)


def read(path, table, body_id=None, absolute_time=False, progress=None):
    """Read k4abt JSON into (t [s], positions (N, 11, 3) depth camera frame [m], valid (N,))."""
    try:
        with open(path, "r", encoding="utf-8") as f:
            doc = json.load(f)
    except json.JSONDecodeError as e:
        raise ValueError(f"{path}:{e.lineno}:{e.colno}: invalid JSON: {e.msg}") from None
    if not isinstance(doc, dict) or not isinstance(doc.get("frames"), list):
        raise ValueError(f"{path}: expected an object with a 'frames' list")
    names = doc.get("joint_names", list(mapping.K4ABT_JOINTS))
    if not isinstance(names, list) or not all(isinstance(n, str) for n in names):
        raise ValueError(f"{path}: joint_names must be a list of strings")
    names = [n[len("K4ABT_JOINT_"):] if n.upper().startswith("K4ABT_JOINT_") else n for n in names]
    res = mapping.resolve(table, names)
    nj = len(names)
    frames = doc["frames"]
    if not frames:
        raise ValueError(f"{path}: no frames")
    if body_id is None:
        for fr in frames:
            bodies = fr.get("bodies") if isinstance(fr, dict) else None
            if bodies:
                body_id = bodies[0].get("body_id") if isinstance(bodies[0], dict) else None
                break
    if progress:
        progress.total = len(frames)
    t = np.empty(len(frames))
    P = np.full((len(frames), nj, 3), math.nan)
    valid = np.zeros(len(frames), dtype=bool)
    for k, fr in enumerate(frames):
        where = f"{path}: frames[{k}]"
        if progress:
            progress.step()
        if not isinstance(fr, dict):
            raise ValueError(f"{where}: not an object")
        ts = fr.get("timestamp_usec")
        if isinstance(ts, bool) or not isinstance(ts, (int, float)) or not math.isfinite(ts):
            raise ValueError(f"{where}.timestamp_usec: missing or not a number")
        t[k] = ts * 1e-6
        if k and not t[k] > t[k - 1]:
            raise ValueError(f"{where}.timestamp_usec: {ts} does not increase")
        bodies = fr.get("bodies", [])
        if not isinstance(bodies, list):
            raise ValueError(f"{where}.bodies: not a list")
        for b, body in enumerate(bodies):
            if not isinstance(body, dict) or body.get("body_id") != body_id:
                continue
            jp = body.get("joint_positions")
            if not isinstance(jp, list) or len(jp) != nj:
                got = len(jp) if isinstance(jp, list) else type(jp).__name__
                raise ValueError(f"{where}.bodies[{b}].joint_positions: expected {nj} joints, got {got}")
            for i, xyz in enumerate(jp):
                try:
                    if not isinstance(xyz, list) or len(xyz) != 3:
                        raise TypeError
                    P[k, i] = [_num(v) * MM for v in xyz]
                except TypeError:
                    raise ValueError(f"{where}.bodies[{b}].joint_positions[{i}]: expected [x, y, z]"
                                     f" numbers, got {xyz!r}") from None
            if np.any(np.isinf(P[k])):
                raise ValueError(f"{where}.bodies[{b}]: infinite coordinate")
            valid[k] = True
            break
    if not absolute_time:
        t = t - t[0]
    return t, mapping.apply(res, P), valid


def main(argv=None):
    p = make_parser(TOOL, "Import Azure Kinect Body Tracking JSON into a project trace (world, m).",
                    __doc__.split("\n\n", 2)[2] + "\n" + mapping.table_text(mapping.K4ABT_MAP))
    p.add_argument("input", help="k4abt JSON file")
    p.add_argument("--body-id", type=int, default=None,
                   help="body_id to import (default: the first body of the first frame with one)")
    p.add_argument("--absolute-time", action="store_true", help="keep the source times (default: t0 = 0)")
    align.add_arguments(p, default_up="-y")
    add_common(p)
    a = p.parse_args(argv)
    M = align.from_arguments(a)
    table = mapping.parse_overrides(a.map, mapping.K4ABT_MAP)
    prog = Progress(TOOL, "frames", 0, a.progress_every, a.quiet)
    t, cam, valid = read(a.input, table, a.body_id, a.absolute_time, prog)
    trace = align.world_trace(M, t, cam, valid)
    write_trace(a.output, trace)
    prog.finish(f"wrote {len(trace)} frames ({int(np.sum(~trace.frame_ok()))} invalid) to {a.output}")
    return 0


if __name__ == "__main__":
    sys.exit(run(TOOL, main, sys.argv[1:]))

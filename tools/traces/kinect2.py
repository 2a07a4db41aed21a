"""Kinect v2 CSV -> project trace.

    python -m traces.kinect2 IN.csv -o OUT.csv [--body N] [--reject-inferred] [--absolute-time]
                             [--up y|z|-y] [--yaw-deg D] [--p0 X,Y,Z | --transform FILE]
                             [--map J=NAME] [--quiet]

Accepted CSV layout (one header line, comma-separated, one row per body frame; column names are
matched case-insensitively, extra columns are ignored, only the joints the mapping uses are needed):

  t                 [s]   frame time, or instead
  RelativeTime      [100 ns ticks]  the SDK's BodyFrame.RelativeTime (exactly one of the two)
  BodyIndex         optional, 0..5: rows of several bodies; --body picks one (default: the first row's)
  IsTracked         optional, 1/0 (or true/false): Body.IsTracked; 0 makes the frame invalid
  <Joint>_X, <Joint>_Y, <Joint>_Z   [m, Kinect camera space: x to the sensor's left, y up,
                    z out of the sensor], <Joint> a JointType name (SpineBase, SpineMid, Neck, Head,
                    ShoulderLeft, ElbowLeft, WristLeft, HandLeft, ShoulderRight, ..., SpineShoulder,
                    HandTipLeft, ThumbLeft, HandTipRight, ThumbRight)
  <Joint>_TrackingState  optional, 0/1/2 or NotTracked/Inferred/Tracked

A frame is invalid (valid=0) when IsTracked is 0, a needed coordinate is empty or NaN, or a needed
joint is NotTracked (or Inferred, with --reject-inferred). Times must increase; the trace's t starts
at 0 at the first row (unless --absolute-time). Camera space is y-up: --up y (default).
"""

import math
import sys

import numpy as np

from . import align, mapping
from .progress import Progress, add_common, make_parser, run
from .trace_io import MAX_ABS_COORD, write_trace

TOOL = "traces.kinect2"
STATES = {"0": 0, "1": 1, "2": 2, "nottracked": 0, "inferred": 1, "tracked": 2}
BOOLS = {"0": False, "1": True, "false": False, "true": True}


def _col(index, name):
    return index.get(name.lower())


def _coord(path, lineno, name, cell):
    cell = cell.strip()
    if cell == "":
        return math.nan
    try:
        v = float(cell)
    except ValueError:
        raise ValueError(f"{path}:{lineno}: column {name}: {cell!r} is not a number") from None
    if math.isinf(v):
        raise ValueError(f"{path}:{lineno}: column {name}: {cell!r} is not finite")
    if abs(v) > MAX_ABS_COORD:  # camera space is metres; found by fuzz/py (fuzz/regressions/py_kinect2/)
        raise ValueError(f"{path}:{lineno}: column {name}: {cell!r} is beyond +-{MAX_ABS_COORD:g} m (not metres?)")
    return v


def read(path, table, body=None, reject_inferred=False, absolute_time=False, progress=None):
    """Read a Kinect v2 CSV into (t [s], positions (N, 11, 3) camera space [m], valid (N,))."""
    with open(path, "r", encoding="utf-8-sig", newline="") as f:
        lines = f.read().splitlines()
    if not lines or not lines[0].strip():
        raise ValueError(f"{path}:1: empty file (expected a header line)")
    header = [h.strip() for h in lines[0].split(",")]
    index = {}
    for i, h in enumerate(header):
        if h.lower() in index:
            raise ValueError(f"{path}:1: duplicate column {h!r}")
        index[h.lower()] = i
    t_col, rt_col = _col(index, "t"), _col(index, "RelativeTime")
    if (t_col is None) == (rt_col is None):
        raise ValueError(f"{path}:1: need exactly one time column: t [s] or RelativeTime [100 ns]")
    body_col, tracked_col = _col(index, "BodyIndex"), _col(index, "IsTracked")
    res = mapping.resolve(table, mapping.KINECT2_JOINTS)
    used = sorted({i for idx in res.values() for i in idx})
    xyz_cols, state_cols = {}, {}
    for i in used:
        name = mapping.KINECT2_JOINTS[i]
        cols = [_col(index, f"{name}_{a}") for a in "XYZ"]
        if any(c is None for c in cols):
            missing = [f"{name}_{a}" for a, c in zip("XYZ", cols) if c is None]
            raise ValueError(f"{path}:1: missing column(s) {', '.join(missing)}")
        xyz_cols[i] = cols
        state_cols[i] = _col(index, f"{name}_TrackingState")
    if progress:
        progress.total = len(lines) - 1
    ts, frames, valid = [], [], []
    nj = len(mapping.KINECT2_JOINTS)
    for k in range(1, len(lines)):
        lineno = k + 1
        if progress:
            progress.step()
        if not lines[k].strip():
            continue
        cells = lines[k].split(",")
        if len(cells) != len(header):
            raise ValueError(f"{path}:{lineno}: {len(cells)} columns, header has {len(header)}")
        if body_col is not None:
            try:
                b = int(cells[body_col])
            except ValueError:
                raise ValueError(f"{path}:{lineno}: BodyIndex {cells[body_col]!r} is not an integer") from None
            if body is None:
                body = b
            if b != body:
                continue
        tcell = cells[t_col if t_col is not None else rt_col].strip()
        try:
            tv = float(tcell) if t_col is not None else int(tcell) * 1e-7
        except ValueError:
            raise ValueError(f"{path}:{lineno}: time {tcell!r} is not a number") from None
        if not math.isfinite(tv):
            raise ValueError(f"{path}:{lineno}: time must be finite")
        if ts and not tv > ts[-1]:
            raise ValueError(f"{path}:{lineno}: time {tcell} does not increase")
        ok = True
        if tracked_col is not None:
            flag = cells[tracked_col].strip().lower()
            if flag not in BOOLS:
                raise ValueError(f"{path}:{lineno}: IsTracked must be 1/0/true/false, got {flag!r}")
            ok = BOOLS[flag]
        P = np.full((nj, 3), math.nan)
        for i in used:
            P[i] = [_coord(path, lineno, header[c], cells[c]) for c in xyz_cols[i]]
            sc = state_cols[i]
            if sc is not None:
                s = cells[sc].strip().lower()
                if s not in STATES:
                    raise ValueError(f"{path}:{lineno}: {header[sc]} {cells[sc]!r} is not a TrackingState")
                if STATES[s] == 0 or (reject_inferred and STATES[s] == 1):
                    ok = False
        ts.append(tv)
        frames.append(P)
        valid.append(ok)
    if not ts:
        raise ValueError(f"{path}: no frames" + (f" for body {body}" if body is not None else ""))
    t = np.array(ts)
    if not absolute_time:
        t = t - t[0]
    return t, mapping.apply(res, np.array(frames)), np.array(valid)


def main(argv=None):
    p = make_parser(TOOL, "Import a Kinect v2 skeleton CSV into a project trace (world frame, m).",
                    __doc__.split("\n\n", 2)[2] + "\n" + mapping.table_text(mapping.KINECT2_MAP))
    p.add_argument("input", help="Kinect v2 CSV file")
    p.add_argument("--body", type=int, default=None, help="BodyIndex to import (default: the first row's)")
    p.add_argument("--reject-inferred", action="store_true",
                   help="treat Inferred joints as invalid (default: only NotTracked)")
    p.add_argument("--absolute-time", action="store_true", help="keep the source times (default: t0 = 0)")
    align.add_arguments(p, default_up="y")
    add_common(p)
    a = p.parse_args(argv)
    M = align.from_arguments(a)
    table = mapping.parse_overrides(a.map, mapping.KINECT2_MAP)
    prog = Progress(TOOL, "rows", 0, a.progress_every, a.quiet)
    t, cam, valid = read(a.input, table, a.body, a.reject_inferred, a.absolute_time, prog)
    trace = align.world_trace(M, t, cam, valid)
    write_trace(a.output, trace)
    prog.finish(f"wrote {len(trace)} frames ({int(np.sum(~trace.frame_ok()))} invalid) to {a.output}")
    return 0


if __name__ == "__main__":
    sys.exit(run(TOOL, main, sys.argv[1:]))

"""BVH motion capture -> project trace.

    python -m traces.bvh IN.bvh -o OUT.csv [--scale cm|mm|m|in|FACTOR] [--up y|z|-y]
                         [--yaw-deg D] [--p0 X,Y,Z | --transform FILE] [--map J=NAME] [--quiet]

Forward kinematics of the HIERARCHY, per frame of MOTION: for joint j with parent P,

    p_j = p_P + R_P (OFFSET_j + t_j),   R_j = R_P R_c1(a1) R_c2(a2) R_c3(a3)

where t_j collects j's Xposition/Yposition/Zposition channels (zero if it has none) and
c1 c2 c3 are j's rotation channels in the order they are listed in its CHANNELS line (so
"Zrotation Xrotation Yrotation" is Rz Rx Ry), angles in degrees. A root has p_P = 0, R_P = I.
Every joint may list its own channel set and order. Frame k has t = k * Frame Time.
Then positions are scaled to metres and aligned to the world (traces.align).
"""

import sys

import numpy as np

from . import align, mapping
from .progress import Progress, add_common, make_parser, run
from .trace_io import Trace, write_trace

TOOL = "traces.bvh"
UNITS = {"m": 1.0, "cm": 0.01, "mm": 0.001, "in": 0.0254}
POS_CHANNELS = {"xposition": 0, "yposition": 1, "zposition": 2}
ROT_CHANNELS = {"xrotation": 0, "yrotation": 1, "zrotation": 2}


class BvhJoint:
    def __init__(self, name, parent, line):
        self.name, self.parent, self.line = name, parent, line
        self.offset = None      # [source units], in the parent's frame
        self.channels = []      # lower-case channel names in file order
        self.start = 0          # index of the first channel in a MOTION row


class Bvh:
    def __init__(self, joints, frame_time, motion):
        self.joints = joints            # list of BvhJoint, parents before children
        self.frame_time = frame_time    # [s]
        self.motion = motion            # (F, C) channel values (positions in source units, deg)


def _err(path, line, msg):
    return ValueError(f"{path}:{line}: {msg}")


def _floats(path, line, toks, n, what):
    if len(toks) != n:
        raise _err(path, line, f"{what}: expected {n} numbers, got {len(toks)}")
    try:
        return [float(x) for x in toks]
    except ValueError:
        raise _err(path, line, f"{what}: not a number in {' '.join(toks)!r}") from None


def parse(path, progress=None):
    """Parse a BVH file; ValueError('file:line: ...') if malformed."""
    with open(path, "r", encoding="utf-8-sig") as f:
        lines = f.read().splitlines()
    k = 0
    while k < len(lines) and not lines[k].strip():
        k += 1
    if k >= len(lines) or lines[k].split()[0] != "HIERARCHY":
        raise _err(path, k + 1, "expected HIERARCHY")
    k += 1
    joints, stack, end_depth = [], [], 0   # stack: open joint indices; end_depth: open End Sites
    expect_brace = None
    while True:
        if k >= len(lines):
            raise _err(path, k, "unexpected end of file in HIERARCHY (no MOTION)")
        toks, lineno = lines[k].split(), k + 1
        k += 1
        if not toks:
            continue
        key = toks[0]
        if expect_brace is not None:
            if toks != ["{"]:
                raise _err(path, lineno, f"expected '{{' after {expect_brace}")
            expect_brace = None
            continue
        if key == "MOTION":
            if stack or end_depth:
                raise _err(path, lineno, "MOTION before the hierarchy's closing '}'")
            break
        if key in ("ROOT", "JOINT"):
            if end_depth:
                raise _err(path, lineno, f"{key} inside an End Site")
            if (key == "ROOT") != (not stack):
                raise _err(path, lineno, "ROOT must be top-level and JOINT inside a joint")
            if len(toks) < 2:
                raise _err(path, lineno, f"{key} without a name")
            name = " ".join(toks[1:])
            if any(j.name == name for j in joints):
                raise _err(path, lineno, f"duplicate joint name {name!r}")
            joints.append(BvhJoint(name, stack[-1] if stack else -1, lineno))
            stack.append(len(joints) - 1)
            expect_brace = f"{key} {name}"
            if toks[-1] == "{":  # "JOINT name {" on one line
                joints[-1].name = " ".join(toks[1:-1])
                expect_brace = None
        elif key == "End":
            if toks[:2] != ["End", "Site"] or not stack or end_depth:
                raise _err(path, lineno, "misplaced End Site")
            end_depth = 1
            expect_brace = None if toks[-1] == "{" else "End Site"
        elif key == "OFFSET":
            vals = _floats(path, lineno, toks[1:], 3, "OFFSET")
            if not end_depth:
                if not stack or joints[stack[-1]].offset is not None:
                    raise _err(path, lineno, "misplaced or repeated OFFSET")
                joints[stack[-1]].offset = np.array(vals)
        elif key == "CHANNELS":
            if end_depth or not stack or joints[stack[-1]].channels:
                raise _err(path, lineno, "misplaced or repeated CHANNELS")
            try:
                n = int(toks[1])
            except (IndexError, ValueError):
                raise _err(path, lineno, "CHANNELS needs a count") from None
            names = [c.lower() for c in toks[2:]]
            if len(names) != n:
                raise _err(path, lineno, f"CHANNELS {n} lists {len(names)} channels")
            for c in names:
                if c not in POS_CHANNELS and c not in ROT_CHANNELS:
                    raise _err(path, lineno, f"unknown channel {c!r}")
            if len(set(names)) != len(names):
                raise _err(path, lineno, "repeated channel")
            joints[stack[-1]].channels = names
        elif key == "}":
            if end_depth:
                end_depth = 0
            elif stack:
                j = joints[stack.pop()]
                if j.offset is None:
                    raise _err(path, j.line, f"joint {j.name!r} has no OFFSET")
            else:
                raise _err(path, lineno, "unbalanced '}'")
        else:
            raise _err(path, lineno, f"unexpected {key!r} in HIERARCHY")
    if not joints:
        raise _err(path, k, "empty hierarchy")
    start = 0
    for j in joints:
        j.start = start
        start += len(j.channels)
    nchan = start
    frames, frame_time = None, None
    while k < len(lines) and (frames is None or frame_time is None):
        line, lineno = lines[k].strip(), k + 1
        k += 1
        if not line:
            continue
        if line.startswith("Frames:"):
            try:
                frames = int(line.split(":", 1)[1])
            except ValueError:
                raise _err(path, lineno, "Frames: needs an integer") from None
            if frames < 1:
                raise _err(path, lineno, "Frames: must be at least 1")
        elif line.startswith("Frame Time:"):
            frame_time = _floats(path, lineno, line.split(":", 1)[1].split(), 1, "Frame Time")[0]
            if not frame_time > 0.0 or frame_time == float("inf"):
                raise _err(path, lineno, "Frame Time must be positive")
        else:
            raise _err(path, lineno, "expected 'Frames:' and 'Frame Time:' after MOTION")
    if frames is None or frame_time is None:
        raise _err(path, k, "missing 'Frames:' or 'Frame Time:'")
    motion = np.empty((frames, nchan))
    if progress:
        progress.total = frames
    row = 0
    for kk in range(k, len(lines)):
        toks = lines[kk].split()
        if not toks:
            continue
        if row >= frames:
            raise _err(path, kk + 1, f"more motion rows than Frames: {frames}")
        motion[row] = _floats(path, kk + 1, toks, nchan, f"frame {row}")
        row += 1
        if progress:
            progress.step()
    if row != frames:
        raise _err(path, len(lines), f"Frames: {frames} but {row} motion rows")
    return Bvh(joints, frame_time, motion)


def _rot(axis, deg):
    """(F, 3, 3) elementary rotations about axis 0/1/2 by angles in degrees."""
    a = np.radians(deg)
    c, s = np.cos(a), np.sin(a)
    R = np.zeros((a.shape[0], 3, 3))
    i, j = [(1, 2), (2, 0), (0, 1)][axis]   # the plane the rotation acts in
    R[:, axis, axis] = 1.0
    R[:, i, i] = c
    R[:, j, j] = c
    R[:, i, j] = -s
    R[:, j, i] = s
    return R


def forward_kinematics(bvh):
    """(F, J, 3) joint positions in the BVH frame [source units]."""
    F, J = bvh.motion.shape[0], len(bvh.joints)
    P = np.zeros((F, J, 3))
    R = np.zeros((F, J, 3, 3))
    for idx, j in enumerate(bvh.joints):
        vals = bvh.motion[:, j.start:j.start + len(j.channels)]
        trans = np.tile(j.offset, (F, 1))
        Rl = np.tile(np.eye(3), (F, 1, 1))
        for c, name in enumerate(j.channels):
            if name in POS_CHANNELS:
                trans[:, POS_CHANNELS[name]] += vals[:, c]
            else:
                Rl = Rl @ _rot(ROT_CHANNELS[name], vals[:, c])
        if j.parent < 0:
            P[:, idx] = trans
            R[:, idx] = Rl
        else:
            Rp = R[:, j.parent]
            P[:, idx] = P[:, j.parent] + np.einsum("fab,fb->fa", Rp, trans)
            R[:, idx] = Rp @ Rl
    return P


def parse_scale(text):
    if text in UNITS:
        return UNITS[text]
    v = float(text)
    if not v > 0.0 or v == float("inf"):
        raise ValueError(f"--scale must be positive, got {text!r}")
    return v


def to_trace(bvh, table, M, scale):
    res = mapping.resolve(table, [j.name for j in bvh.joints], strip_namespace=True)
    src = forward_kinematics(bvh) * scale
    world = align.apply(M, mapping.apply(res, src))
    t = np.arange(bvh.motion.shape[0]) * bvh.frame_time
    valid = np.all(np.isfinite(world), axis=(1, 2))
    trace = Trace(t=t, pos=world, valid=valid)
    # every caller gets a valid trace or the ValueError (a motion that lands beyond +-50 m or at
    # infinity), not only the CLI through write_trace: fuzz/regressions/py_bvh/crash-074d3d5e...
    trace.check()
    return trace


def main(argv=None):
    p = make_parser(TOOL, "Import a BVH motion capture file into a project trace (world frame, m).",
                    mapping.table_text(mapping.BVH_MAP) +
                    "\n\nunits: --scale cm (default), mm, m, in, or a factor to metres.\n"
                    "BVH is y-up by convention: --up y (default) turns it to world z before R, p0.")
    p.add_argument("input", help="BVH file")
    p.add_argument("--scale", type=parse_scale, default=UNITS["cm"], metavar="UNIT|FACTOR",
                   help="source units to metres: cm (default), mm, m, in, or a number")
    align.add_arguments(p, default_up="y")
    add_common(p)
    a = p.parse_args(argv)
    M = align.from_arguments(a)
    table = mapping.parse_overrides(a.map, mapping.BVH_MAP)
    prog = Progress(TOOL, "frames", 0, a.progress_every, a.quiet)
    bvh = parse(a.input, prog)
    trace = to_trace(bvh, table, M, a.scale)
    write_trace(a.output, trace)
    prog.total = len(trace)
    prog.finish(f"wrote {len(trace)} frames ({trace.t[-1]:.3f} s) to {a.output}")
    return 0


if __name__ == "__main__":
    sys.exit(run(TOOL, main, sys.argv[1:]))

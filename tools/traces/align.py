"""Sensor-to-world alignment (thesis §4.1.1, §5.1.1).

A raw skeleton point p (source units) becomes a world point

    p_W = R A_up (s p) + p0                                   (§5.1.1: p_W = Rz(gamma) p + p0)

  s       the unit scale to metres (BVH --scale; Kinect v2 is in m; k4abt is in mm)
  A_up    the source's up-axis convention turned into z-up (--up):
            z   identity (the source is already z-up, like the thesis' mocap)
            y   y-up source (BVH, Kinect v2 camera space): Rx(+90 deg), (x, y, z) -> (x, -z, y)
            -y  y-down source (Azure Kinect depth camera): Rx(-90 deg), (x, y, z) -> (x, z, -y)
  R, p0   the fixed rigid transform: R = Rz(--yaw-deg) with default yaw -135 deg and
          p0 = (-0.20, -0.40, 0.705) m (§5.1.1), or the 4x4 matrix of --transform FILE.

A --transform file holds the 4x4 homogeneous matrix [R p0; 0 0 0 1] (p0 in metres), four lines of
four numbers separated by spaces or commas; '#' starts a comment. R must be a rotation (orthonormal,
det +1, to 1e-6) and the last row 0 0 0 1. The file replaces --yaw-deg and --p0; --up still
applies first (give --up z if the matrix already maps the sensor's own axes to the world).
"""

import math

import numpy as np

DEFAULT_YAW_DEG = -135.0                 # gamma [deg], §4.1.1 / §5.1.1
DEFAULT_P0 = (-0.20, -0.40, 0.705)       # p0 [m, world], §5.1.1
ROT_TOL = 1e-6

UP_AXES = {
    "z": np.eye(3),
    "y": np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]]),   # Rx(+90 deg)
    "-y": np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]]),  # Rx(-90 deg)
}


def rot_z(yaw_rad):
    c, s = math.cos(yaw_rad), math.sin(yaw_rad)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def homogeneous(R, p):
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = p
    return T


def check_rigid(T, where):
    """Raise ValueError unless T is a finite 4x4 rigid transform."""
    T = np.asarray(T, dtype=float)
    if T.shape != (4, 4):
        raise ValueError(f"{where}: expected a 4x4 matrix, got shape {T.shape}")
    if not np.all(np.isfinite(T)):
        raise ValueError(f"{where}: matrix has non-finite entries")
    if np.max(np.abs(T[3] - [0.0, 0.0, 0.0, 1.0])) > ROT_TOL:
        raise ValueError(f"{where}: last row must be 0 0 0 1, got {T[3].tolist()}")
    R = T[:3, :3]
    err = np.max(np.abs(R.T @ R - np.eye(3)))
    if err > ROT_TOL or np.linalg.det(R) < 0.0:
        raise ValueError(f"{where}: upper-left 3x3 is not a rotation (|R^T R - I| = {err:.2e}, "
                         f"det = {np.linalg.det(R):.6f})")
    return T


def load_matrix(path):
    """Read a 4x4 transform file (see module doc); errors are 'file:line: message'."""
    rows = []
    with open(path, "r", encoding="utf-8") as f:
        for lineno, raw in enumerate(f, 1):
            line = raw.split("#", 1)[0].replace(",", " ").split()
            if not line:
                continue
            try:
                vals = [float(x) for x in line]
            except ValueError:
                raise ValueError(f"{path}:{lineno}: not a row of numbers: {raw.strip()!r}") from None
            if len(vals) != 4:
                raise ValueError(f"{path}:{lineno}: expected 4 numbers, got {len(vals)}")
            rows.append(vals)
            if len(rows) > 4:
                raise ValueError(f"{path}:{lineno}: more than 4 rows")
    if len(rows) != 4:
        raise ValueError(f"{path}: expected 4 rows of 4 numbers, got {len(rows)}")
    return check_rigid(np.array(rows), str(path))


def parse_vec3(text):
    parts = text.replace(" ", "").split(",")
    if len(parts) != 3:
        raise ValueError(f"expected x,y,z, got {text!r}")
    v = [float(p) for p in parts]
    if not all(math.isfinite(x) for x in v):
        raise ValueError(f"non-finite component in {text!r}")
    return np.array(v)


def add_arguments(parser, default_up):
    """Add the alignment options (--yaw-deg, --p0, --transform, --up) to an argparse parser."""
    g = parser.add_argument_group(
        "sensor-to-world alignment (p_W = R A_up (scale p) + p0, thesis §5.1.1)")
    g.add_argument("--yaw-deg", type=float, default=None,
                   help=f"yaw of the fixed transform R = Rz(yaw) [deg] (default {DEFAULT_YAW_DEG:g})")
    g.add_argument("--p0", type=parse_vec3, default=None, metavar="X,Y,Z",
                   help="translation p0 [m, world] (default %s)" % ",".join(f"{v:g}" for v in DEFAULT_P0))
    g.add_argument("--transform", metavar="FILE", default=None,
                   help="4x4 matrix file [R p0; 0 0 0 1] replacing --yaw-deg/--p0")
    g.add_argument("--up", choices=sorted(UP_AXES), default=default_up,
                   help=f"the source's up axis, turned into world z first (default {default_up})")


def from_arguments(args):
    """The 4x4 transform (R A_up, p0) from parsed alignment options; ValueError if inconsistent."""
    if args.transform is not None:
        if args.yaw_deg is not None or args.p0 is not None:
            raise ValueError("--transform replaces --yaw-deg and --p0: give one or the other")
        T = load_matrix(args.transform)
    else:
        yaw = DEFAULT_YAW_DEG if args.yaw_deg is None else args.yaw_deg
        p0 = np.array(DEFAULT_P0) if args.p0 is None else args.p0
        T = homogeneous(rot_z(math.radians(yaw)), p0)
    return compose(T, args.up)


def compose(T, up):
    """T (4x4, applied to z-up points) composed with the up-axis change: a 4x4 for raw points."""
    M = T.copy()
    M[:3, :3] = T[:3, :3] @ UP_AXES[up]
    return M


def apply(M, points_m):
    """Apply a 4x4 transform to points (..., 3) already scaled to metres; NaN stays NaN."""
    P = np.asarray(points_m, dtype=float)
    return P @ M[:3, :3].T + M[:3, 3]


def world_trace(M, t, cam, valid):
    """The trace of camera-frame joints cam (F, J, 3) [m] under M: a frame is valid when the
    sensor said so and every world coordinate is finite. Checked (Trace.check): a motion that
    lands beyond +-50 m or at infinity is the ValueError, for every caller (the importers' CLIs
    and the fuzz harness; fuzz/regressions/py_k4abt/crash-2a35da1c...)."""
    from .trace_io import Trace

    world = apply(M, cam)
    trace = Trace(t=t, pos=world, valid=valid & np.all(np.isfinite(world), axis=(1, 2)))
    trace.check()
    return trace

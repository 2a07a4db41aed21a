"""The project trace format (docs/DESIGN.md §8): reader and writer with strict validation.

A trace is a CSV file with one header line and one row per skeleton frame:

    t,HC_x,HC_y,HC_z,SC_x,...,SPINE_z,valid

  t            [s]  frame time, finite, strictly increasing from row to row
  <J>_x,_y,_z  [m]  position of joint J in the world frame, J in JOINTS (in that order)
  valid        1/0  the tracker's validity flag

A frame with valid=0, or with an empty or NaN coordinate cell, is an *invalid frame*: it is data,
not an error (the firmware's conditioning turns it into FAULT / hold-last-good). Everything else
that does not fit (header, column count, non-numeric or infinite cells, t not increasing, a valid
flag other than 0/1, a coordinate outside +-MAX_ABS_COORD m) is an error reported as
`file:line: message`.
"""

import math
import re
import sys
from dataclasses import dataclass

import numpy as np

JOINTS = ("HC", "SC", "HEAD", "LS", "LE", "LW", "RS", "RE", "RW", "ABD", "SPINE")
COLUMNS = ("t",) + tuple(f"{j}_{a}" for j in JOINTS for a in "xyz") + ("valid",)
NUM_JOINTS = len(JOINTS)
# |coordinate| above this is refused: a world-frame trace of a cell is metres, not millimetres.
MAX_ABS_COORD = 50.0  # [m]


class TraceFormatError(ValueError):
    """A malformed trace file; str() is 'file:line: message'."""

    def __init__(self, path, line, message):
        self.path = str(path)
        self.line = line
        self.message = message
        super().__init__(f"{self.path}:{line}: {message}")


@dataclass
class Trace:
    """A skeleton trace in memory.

    t     (N,) float    [s]
    pos   (N, 11, 3)    [m, world frame], joints in JOINTS order, NaN where the source had none
    valid (N,) bool     the validity flag (a frame is usable only if frame_ok())
    """

    t: np.ndarray
    pos: np.ndarray
    valid: np.ndarray

    def __post_init__(self):
        self.t = np.asarray(self.t, dtype=float).reshape(-1)
        self.pos = np.asarray(self.pos, dtype=float)
        self.valid = np.asarray(self.valid, dtype=bool).reshape(-1)
        n = self.t.shape[0]
        if self.pos.shape != (n, NUM_JOINTS, 3):
            raise ValueError(f"trace: pos has shape {self.pos.shape}, expected ({n}, {NUM_JOINTS}, 3)")
        if self.valid.shape != (n,):
            raise ValueError(f"trace: valid has shape {self.valid.shape}, expected ({n},)")

    def __len__(self):
        return self.t.shape[0]

    def frame_ok(self):
        """(N,) bool: valid flag set and every coordinate finite."""
        return self.valid & np.all(np.isfinite(self.pos), axis=(1, 2))

    def joint(self, name):
        """(N, 3) positions of one joint [m, world]."""
        return self.pos[:, JOINTS.index(name), :]

    def check(self):
        """Raise ValueError unless t is finite and strictly increasing and coordinates are sane."""
        if len(self) == 0:
            raise ValueError("trace has no frames")
        if not np.all(np.isfinite(self.t)):
            raise ValueError(f"trace: t is not finite at frame {int(np.argmin(np.isfinite(self.t)))}")
        bad = np.nonzero(np.diff(self.t) <= 0.0)[0]
        if bad.size:
            k = int(bad[0]) + 1
            raise ValueError(f"trace: t does not increase at frame {k} "
                             f"({self.t[k]!r} after {self.t[k - 1]!r})")
        if np.any(np.isinf(self.pos)):
            raise ValueError("trace: infinite coordinate (use NaN for a missing value)")
        with np.errstate(invalid="ignore"):
            if np.any(np.abs(self.pos) > MAX_ABS_COORD):
                raise ValueError(f"trace: coordinate beyond +-{MAX_ABS_COORD} m (not metres?)")


def _fmt(v, precision):
    s = f"{v:.{precision}f}"
    # "-0.000000" and "0.000000" are the same number: write one spelling (stable files).
    if s.startswith("-") and float(s) == 0.0:
        s = s[1:]
    return s


def format_rows(trace, precision=6):
    """Yield the CSV lines (without newline) of a trace, header first."""
    trace.check()
    yield ",".join(COLUMNS)
    ok = trace.frame_ok()
    for k in range(len(trace)):
        cells = [_fmt(trace.t[k], precision)]
        for v in trace.pos[k].reshape(-1):
            cells.append("" if math.isnan(v) else _fmt(v, precision))
        cells.append("1" if ok[k] else "0")
        yield ",".join(cells)


def write_trace(path, trace, precision=6):
    """Write a trace to path ('-' = stdout). Rows with valid=0 keep their coordinates; NaN
    coordinates are written as empty cells (and make the frame invalid)."""
    lines = list(format_rows(trace, precision))
    text = "\n".join(lines) + "\n"
    if str(path) == "-":
        sys.stdout.write(text)
    else:
        with open(path, "w", encoding="ascii", newline="\n") as f:
            f.write(text)


_NUMBER = re.compile(r"[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?|[+-]?(nan|inf|infinity)", re.I)


def _number(path, lineno, column, cell):
    # Plain decimal numbers only: no spaces, no '1_000', no hex (the C readers do not take them).
    if not _NUMBER.fullmatch(cell):
        raise TraceFormatError(path, lineno, f"column {column}: {cell!r} is not a number")
    return float(cell)


def read_trace(path):
    """Read and validate a trace file; raise TraceFormatError('file:line: ...') if malformed."""
    try:
        with open(path, "r", encoding="utf-8-sig", newline="") as f:
            text = f.read()
    except OSError as e:
        raise TraceFormatError(path, 0, f"cannot read: {e.strerror}") from None
    except UnicodeDecodeError as e:
        raise TraceFormatError(path, 0, f"not a text file ({e.reason})") from None
    lines = text.split("\n")
    if lines and lines[-1] == "":
        lines.pop()  # the final newline
    if not lines or lines[0].rstrip("\r") == "":
        raise TraceFormatError(path, 1, "empty file (expected the header line t,HC_x,...,valid)")
    header = lines[0].rstrip("\r").split(",")
    for i, (got, want) in enumerate(zip(header, COLUMNS)):
        if got != want:
            raise TraceFormatError(path, 1, f"header column {i + 1} is {got!r}, expected {want!r}")
    if len(header) != len(COLUMNS):
        raise TraceFormatError(path, 1, f"header has {len(header)} columns, expected {len(COLUMNS)}"
                               f" (t, 3 per joint for {' '.join(JOINTS)}, valid)")
    n = len(lines) - 1
    if n == 0:
        raise TraceFormatError(path, 2, "no frames after the header")
    t = np.empty(n)
    pos = np.empty((n, NUM_JOINTS * 3))
    valid = np.empty(n, dtype=bool)
    for k in range(n):
        lineno = k + 2
        line = lines[k + 1].rstrip("\r")
        if line == "":
            raise TraceFormatError(path, lineno, "empty line")
        cells = line.split(",")
        if len(cells) != len(COLUMNS):
            raise TraceFormatError(path, lineno, f"{len(cells)} columns, expected {len(COLUMNS)}")
        tk = _number(path, lineno, "t", cells[0])
        if not math.isfinite(tk):
            raise TraceFormatError(path, lineno, f"t must be finite, got {cells[0]!r}")
        if k > 0 and not tk > t[k - 1]:
            raise TraceFormatError(path, lineno, f"t={cells[0]} does not increase "
                                   f"(previous row has t={lines[k].split(',')[0]})")
        t[k] = tk
        for c in range(NUM_JOINTS * 3):
            cell = cells[c + 1]
            if cell == "":
                pos[k, c] = math.nan
                continue
            v = _number(path, lineno, COLUMNS[c + 1], cell)
            if math.isinf(v):
                raise TraceFormatError(path, lineno, f"column {COLUMNS[c + 1]}: {cell!r} is not finite"
                                       " (leave the cell empty or write nan for a missing value)")
            if abs(v) > MAX_ABS_COORD:
                raise TraceFormatError(path, lineno, f"column {COLUMNS[c + 1]}: {cell} m is beyond "
                                       f"+-{MAX_ABS_COORD} m (world frame in metres expected)")
            pos[k, c] = v
        flag = cells[-1]
        if flag not in ("0", "1"):
            raise TraceFormatError(path, lineno, f"valid must be 0 or 1, got {flag!r}")
        valid[k] = flag == "1"
    return Trace(t=t, pos=pos.reshape(n, NUM_JOINTS, 3), valid=valid)

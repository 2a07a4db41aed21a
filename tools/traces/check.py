"""Validate project traces and print a one-line summary of each.

    python -m traces.check TRACE.csv [TRACE.csv ...]

Prints 'FILE: N frames, T s, R Hz, K invalid' per good file and 'file:line: message' for a
malformed one; exits 1 if any file is malformed.
"""

import sys

import numpy as np

from .progress import make_parser
from .trace_io import TraceFormatError, read_trace

TOOL = "traces.check"


def summary(path):
    tr = read_trace(path)
    span = tr.t[-1] - tr.t[0]
    rate = (len(tr) - 1) / span if len(tr) > 1 else 0.0
    bad = int(np.sum(~tr.frame_ok()))
    return f"{path}: {len(tr)} frames, {span:.3f} s, {rate:.2f} Hz, {bad} invalid"


def main(argv=None):
    p = make_parser(TOOL, "Validate project trace files (docs/DESIGN.md §8).", None)
    p.add_argument("traces", nargs="+", help="trace CSV files")
    a = p.parse_args(argv)
    status = 0
    for path in a.traces:
        try:
            print(summary(path))
        except TraceFormatError as e:
            print(e, file=sys.stderr)
            status = 1
    return status


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

#!/usr/bin/env python3
"""fuzz/py/fuzz_traces.py - the trace importers (tools/traces: bvh, kinect2, k4abt) on arbitrary
file contents, coverage-guided with atheris (libFuzzer for Python; pinned in tools/requirements.txt).

    fuzz_traces.py bvh|kinect2|k4abt [libFuzzer options] [CORPUS_DIR...]   fuzz (make fuzz)
    fuzz_traces.py bvh|kinect2|k4abt --replay FILE|DIR...                  replay (make test)

The importer's contract, checked for every input: it returns a trace that passes the trace
format's own check (traces.trace_io.Trace.check: at least one frame, t finite and increasing,
coordinates finite or NaN and within +-50 m) with the default alignment of its command line, or
it raises ValueError (its documented error: 'file:line: reason'). Anything else - another
exception type, a warning turned into an error, a trace that fails the check - is a finding.
"""
import os
import sys
import tempfile
import warnings

import numpy as np


def _load(kind):
    from traces import align, bvh, k4abt, kinect2, mapping

    def pipeline(path):
        if kind == "bvh":
            b = bvh.parse(path)
            M = align.compose(align.homogeneous(align.rot_z(0.0), np.zeros(3)), "y")
            return bvh.to_trace(b, mapping.BVH_MAP, M, bvh.UNITS["cm"])
        if kind == "kinect2":
            t, cam, valid = kinect2.read(path, mapping.KINECT2_MAP)
            M = align.compose(align.homogeneous(align.rot_z(0.0), np.zeros(3)), "y")
        else:
            t, cam, valid = k4abt.read(path, mapping.K4ABT_MAP)
            M = align.compose(align.homogeneous(align.rot_z(0.0), np.zeros(3)), "-y")
        return align.world_trace(M, t, cam, valid)

    return pipeline


class Checker:
    SUFFIX = {"bvh": ".bvh", "kinect2": ".csv", "k4abt": ".json"}

    def __init__(self, kind):
        self.kind = kind
        self.pipeline = _load(kind)
        fd, self.path = tempfile.mkstemp(prefix=f"fuzz_{kind}_", suffix=self.SUFFIX[kind])
        os.close(fd)

    def __call__(self, data):
        with open(self.path, "wb") as f:
            f.write(data)
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # a numpy overflow or invalid-value warning is a finding
            try:
                trace = self.pipeline(self.path)
            except ValueError:
                return  # the documented error (TraceFormatError is one)
            trace.check()  # an accepted input must be a valid trace: its ValueError here is a finding
        assert len(trace) >= 1

    def close(self):
        os.unlink(self.path)


def _files(args):
    for a in args:
        if os.path.isdir(a):
            for name in sorted(os.listdir(a)):
                p = os.path.join(a, name)
                if os.path.isfile(p) and not name.startswith("."):
                    yield p
        else:
            yield a


def replay(kind, args):
    check = Checker(kind)
    passed = failed = 0
    try:
        for p in _files(args):
            with open(p, "rb") as f:
                data = f.read()
            try:
                check(data)
                passed += 1
                print(f"ok {p} ({len(data)} bytes)")
            except Exception as e:  # noqa: BLE001 - anything but the documented error is a finding
                failed += 1
                print(f"FAILED {p}: {type(e).__name__}: {e}")
    finally:
        check.close()
    print(f"{passed} passed, {failed} failed")
    return 0 if failed == 0 else 1


def fuzz(kind, argv):
    import atheris

    with atheris.instrument_imports():
        check = Checker(kind)
    atheris.Setup([sys.argv[0]] + argv, check)
    atheris.Fuzz()


def main():
    if len(sys.argv) < 2 or sys.argv[1] not in Checker.SUFFIX:
        print(__doc__, file=sys.stderr)
        return 2
    kind, rest = sys.argv[1], sys.argv[2:]
    if rest[:1] == ["--replay"]:
        return replay(kind, rest[1:])
    fuzz(kind, rest)
    return 0


if __name__ == "__main__":
    sys.exit(main())

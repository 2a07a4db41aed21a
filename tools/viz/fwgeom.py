"""The firmware's safety geometry through `fwcli capsules` (tools/fwcli/cmd_capsules.c): the robot
proxy table, the posed proxies and link frames for a q, and the human capsules for a skeleton, as
the firmware computes them. No table is re-typed here: there is one definition, in the C code.

Frames: W world; links_W[i] is T_W_L for i = 0 (base B), 1..7 (L1..L7), 8 (flange F). Units SI.
"""

import json
import os
import subprocess

import numpy as np

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


def find_fwcli(path=None):
    """fwcli: the given path, else $FWCLI, else build/bin/fwcli of this checkout."""
    cand = path or os.environ.get("FWCLI") or os.path.join(os.environ.get("FW_BUILD", os.path.join(ROOT, "build")),
                                                           "bin", "fwcli")
    if not os.path.isabs(cand):
        cand = os.path.abspath(cand)
    if not os.access(cand, os.X_OK):
        raise OSError(f"{cand}: no fwcli (make build/bin/fwcli, or set FWCLI)")
    return cand


def tf_matrix(rows):
    """A 4x4 numpy array from fwcli's list of rows."""
    return np.asarray(rows, dtype=np.float64).reshape(4, 4)


class FwGeom:
    """A `fwcli capsules` session: one JSON line in, one out."""

    def __init__(self, fwcli=None):
        self.path = find_fwcli(fwcli)

    def query(self, requests):
        """Answers to a list of request dicts (one fwcli process for the whole list)."""
        if not requests:
            return []
        text = "".join(json.dumps(r, allow_nan=False) + "\n" for r in requests)
        p = subprocess.run([self.path, "capsules"], input=text, capture_output=True, text=True, timeout=600)
        if p.returncode != 0:
            raise OSError(f"fwcli capsules: exit {p.returncode}: {p.stderr.strip()}")
        out = [json.loads(line) for line in p.stdout.splitlines() if line.strip()]
        if len(out) != len(requests):
            raise ValueError(f"fwcli capsules: {len(requests)} requests, {len(out)} answers")
        for i, o in enumerate(out):
            if "error" in o:
                raise ValueError(f"fwcli capsules: request {i}: {o['error']}")
        return out

    def tables(self, human=None):
        """{'proxies_L': [...], 'human_cfg': {...}} (the default table, the effective human model)."""
        req = {"human": human} if human else {}
        return self.query([req])[0]


class Live:
    """A long-running `fwcli capsules` process for live mode (one request at a time)."""

    def __init__(self, fwcli=None):
        self.proc = subprocess.Popen([find_fwcli(fwcli), "capsules"], stdin=subprocess.PIPE,
                                     stdout=subprocess.PIPE, text=True, bufsize=1)

    def ask(self, req):
        self.proc.stdin.write(json.dumps(req, allow_nan=False) + "\n")
        self.proc.stdin.flush()
        line = self.proc.stdout.readline()
        if not line:
            raise OSError("fwcli capsules ended")
        o = json.loads(line)
        if "error" in o:
            raise ValueError(f"fwcli capsules: {o['error']}")
        return o

    def close(self):
        if self.proc.poll() is None:
            self.proc.stdin.close()
            self.proc.wait(timeout=10)

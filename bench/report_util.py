"""bench/report_util.py - constants and small helpers shared by bench/report.py, its sections
and bench/cgparse.py (standard library only)."""
import os

# The stages of the tick as fw_ctrl_tick calls them (firmware/ctrl/ctrl_tick.c).
STAGES = [("kin", ("kin_fk", "kin_jacobian"), "kin_fk + kin_jacobian (stage 2)"),
          ("safety", ("safety_step",), "safety_step (stages 3-4)"),
          ("task", ("ctrl_ssm_prepare", "ctrl_ssm_bound", "ctrl_task_reference", "ctrl_task_shape"),
           "SSM bound, reference sample (LSPB phase), task twist (stages 5-6)"),
          ("ik", ("ik_step",), "ik_step (stages 7-10)")]
# Functions whose direct callees the report breaks down.
PARENTS = ("fw_ctrl_tick", "safety_step", "safety_dist_query", "safety_dist_capsule_capsule",
           "safety_segment_closest", "ik_step", "step_checked", "ik_svd_thin", "svd_run")
# Targets of issue 15 (reported, never asserted): host full-tick median, per-tick min-of-two
# p99.9, the Eigen ratio on both tasks, the capsule distance against FCL, the target's
# instructions per tick (adversarial set included), instruction max/min, lockstep RTF; the
# target's clock for the CPI = 1 estimate.
TARGETS = {"median_ns": 5000.0, "p999_ns": 10000.0, "eigen_ratio": 1.5, "fcl_ratio": 8.0,
           "insn_ratio": 1.2, "target_insns": 75000, "rtf": 10.0, "target_mhz": 480.0}


# ------------------------------------------------------------------------------- helpers
def read_kv(path):
    d = {}
    if os.path.exists(path):
        with open(path, errors="replace") as f:
            for line in f:
                if "=" in line:
                    k, v = line.rstrip("\n").split("=", 1)
                    d.setdefault(k, v)
    return d


def num(d, key, default=None):
    try:
        return float(d[key])
    except (KeyError, ValueError):
        return default


def us(ns):
    return "n/a" if ns is None else f"{ns / 1000.0:.2f}"


def verdict(ok):
    return "met" if ok else "**missed**"


class Doc:
    def __init__(self):
        self.lines = []

    def __call__(self, s=""):
        self.lines.append(s)

    def table(self, header, rows):
        self("| " + " | ".join(header) + " |")
        self("|" + "|".join("---" for _ in header) + "|")
        for r in rows:
            self("| " + " | ".join(str(x) for x in r) + " |")
        self()


def child_cost(cg, parent, child):
    for b, v, c in cg.get("children", {}).get(parent, []):
        if b == child:
            return v, c
    return 0.0, 0.0

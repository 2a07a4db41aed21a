"""The sweep's parameter space and its points.

A point is a dict of scenario keys (fwcampaign --set) over the episodes' own defaults; the
empty point is the thesis' settings (every scenario's defaults, Tables 4.1 and 6.2:
r_stop 0.25 m, r_release 0.28 m, T_release 0.05 s, r_caution 0.40 m, h_caution 0.03 m,
T_caution 0.10 s, v_h 1.6 m/s, the episode's drawn period of 1, 2 or 5 ms).

The radii are swept as r_stop and two gaps, so every point is a valid ordering
(r_stop < r_release < r_caution, as the supervisor's configuration check requires):
  r_release = r_stop + gap_release,   r_caution = r_release + gap_caution.
The design is a seeded Latin hypercube (McKay et al. 1979): each of the D dimensions is cut
into N equal strata and every stratum is used by exactly one point; the period is a discrete
dimension whose levels are spread the same way.
"""
from __future__ import annotations

import random
from dataclasses import dataclass

# The thesis' own values of the swept keys (firmware/safety/safety_sup_cfg.c, safety_sp.c).
THESIS = {"r_stop_m": 0.25, "r_release_m": 0.28, "t_release_s": 0.05, "r_caution_m": 0.40,
          "h_caution_m": 0.03, "t_caution_s": 0.10, "v_human_mps": 1.6, "period_s": None}


@dataclass(frozen=True)
class Dim:
    name: str      # the design variable
    lo: float
    hi: float
    unit: str
    doc: str


# Continuous dimensions [lo, hi]; the thesis' value of each lies inside.
DIMS = (
    Dim("r_stop_m", 0.10, 0.35, "m", "stop radius r_stop (safety.r_stop_m)"),
    Dim("gap_release_m", 0.01, 0.08, "m", "hysteresis r_release - r_stop (thesis 0.03 m)"),
    Dim("t_release_s", 0.01, 0.50, "s", "release dwell T_release (safety.t_release_s)"),
    Dim("gap_caution_m", 0.05, 0.30, "m", "r_caution - r_release (thesis 0.12 m)"),
    Dim("h_caution_m", 0.01, 0.08, "m", "caution hysteresis h_caution (safety.h_caution_m)"),
    Dim("t_caution_s", 0.02, 0.50, "s", "caution dwell T_caution (safety.t_caution_s)"),
    Dim("v_human_mps", 1.0, 2.0, "m/s", "the firmware's v_h assumption in S_p (the oracles keep 1.6 m/s)"),
)
# Discrete: the control period; None = the episode's drawn period (1, 2 or 5 ms).
PERIODS = (None, 0.001, 0.002, 0.005)


def _r(x: float, nd: int = 4) -> float:
    return round(float(x), nd)


def point_settings(v: dict) -> dict:
    """Design variables -> scenario keys for fwcampaign --set (values as strings)."""
    r_stop = _r(v["r_stop_m"])
    r_rel = _r(r_stop + v["gap_release_m"])
    r_cau = _r(r_rel + v["gap_caution_m"])
    s = {"r_stop_m": r_stop, "r_release_m": r_rel, "t_release_s": _r(v["t_release_s"]),
         "r_caution_m": r_cau, "h_caution_m": _r(v["h_caution_m"]), "t_caution_s": _r(v["t_caution_s"]),
         "v_human_mps": _r(v["v_human_mps"], 3)}
    if v.get("period_s") is not None:
        s["period_s"] = v["period_s"]
    return {k: f"{x:g}" for k, x in s.items()}


def latin_hypercube(n: int, seed: int) -> list[dict]:
    """n points, each dimension stratified into n cells (one point per cell), seeded."""
    if n < 1:
        return []
    rng = random.Random(seed)
    cols = {}
    for d in DIMS:
        cells = list(range(n))
        rng.shuffle(cells)
        cols[d.name] = [d.lo + (d.hi - d.lo) * (c + rng.random()) / n for c in cells]
    levels = [PERIODS[i % len(PERIODS)] for i in range(n)]
    rng.shuffle(levels)
    return [{**{name: col[i] for name, col in cols.items()}, "period_s": levels[i]} for i in range(n)]


def design(n: int, seed: int) -> list[dict]:
    """The sweep: the thesis' settings first (name "thesis", no keys), then n seeded points."""
    pts = [{"name": "thesis", "settings": {}, "vars": None}]
    for i, v in enumerate(latin_hypercube(n, seed)):
        pts.append({"name": f"p{i:03d}", "settings": point_settings(v), "vars": v})
    return pts


def value_of(point: dict, key: str):
    """A swept key's value at a point (the thesis' for keys the point leaves alone)."""
    s = point["settings"]
    if key in s:
        return float(s[key])
    return THESIS[key]

"""Per-point metrics from the episodes' JSON lines (fields: campaign/README.md).

Definitions (every one computed here from the lines, nothing re-simulated):
- violations: per oracle O1-O7, summed over the episodes inside the assumption and, apart,
  outside it (`inside`: speeds drawn in 0.2-1.6 m/s and the measured person <= 1.6 m/s).
  `violations_judged` is what feasibility counts: every violation inside, except the O4
  windows of an episode the campaign attributes to an injected sensor fault
  (`o4_sensor_fault`: a stop within 0.3 s after a stale, invalid or NaN frame). The thesis
  promises non-chattering transitions only "given valid proximity signals" (§2.5.9); a stale
  stream that stops the robot and then returns is the designed safe reaction. They are counted
  apart (`o4_sensor_inside`); strict=True counts them too.
- completion rate: completed / episodes with a task (S1-S4; S5 holds a pose and never completes).
- time to complete: median and p95 of t_complete_s over the completed episodes; the cycle-time
  overhead is paired against a reference point (the thesis' settings): t - t_ref over the
  episodes both completed, median and p95, plus the episodes the reference completed and this
  point did not.
- stops per approach: mean of stops_per_approach over the S1-S4 episodes with an approach.
- time in HOLD: mean time_in_hold_s per episode [s].
- minimum true clearance: the smallest d_true_min_m of the episodes inside the assumption, and
  its 5th percentile (one bad episode does not hide the rest) [m].
- chattering rate (thesis §8.2): the share of episodes with an O4 window (more than 2 TCP stops
  within 1 s).
- false stops (thesis §8.2: a stop whose true clearance never fell below S_p): fwcampaign marks
  each stop with whether the true clearance fell below S_p(v_r) (the oracles' formula, v_r the
  true witness's speed toward the person) in the approach before it, or below S_p(0) in the
  rest after it until the TCP moves again (checked every 10th tick at rest) ("stop_below_sp");
  a stop without is false. The arrival at the goal is a TCP stop too: in a
  completed episode the last stop is the arrival and is not counted. Episode lines from an older
  fwcampaign without the marks fall back to the upper bound "rested with the true clearance
  still >= S_p(0) = v_h (T_r + T_s0) + C + Z_d + Z_r = 0.192 m".
- resume lag (thesis §8.2): per resume after a stop, from the true person's return above
  r_release to the TCP leaving rest ("resume_lag_s", fwcampaign's Oracles::resume_lag); the
  point's median and p95 over its judged episodes.
"""
from __future__ import annotations

import statistics

ORACLES = ("O1", "O2", "O3", "O4", "O5", "O6", "O7")
SP_REST_M = 1.6 * 0.12  # S_p(0) with the oracles' v_h and T_r (campaign_oracles.h, safety_sp.c)


def quantile(values, p: float):
    """Linear-interpolated quantile (numpy's default), None for no values."""
    v = sorted(x for x in values if x is not None)
    if not v:
        return None
    i = (len(v) - 1) * p
    lo = int(i)
    hi = min(lo + 1, len(v) - 1)
    return v[lo] + (v[hi] - v[lo]) * (i - lo)


def _task(e: dict) -> bool:
    return e.get("scenario") in (1, 2, 3, 4)


def false_stops(e: dict) -> int:
    marks = e.get("stop_below_sp")
    if marks is not None:
        marks = list(marks)
        if e.get("completed") and marks:
            marks = marks[:-1]  # the arrival at the goal
        return sum(1 for below in marks if not below)
    cs = list(e.get("clearance_at_stop_m") or [])
    if e.get("completed") and cs:
        cs = cs[:-1]
    return sum(1 for c in cs if c is not None and c >= SP_REST_M)


def point_metrics(episodes: list[dict], strict: bool = False) -> dict:
    ok = [e for e in episodes if "error" not in e]
    inside = [e for e in ok if e.get("inside")]
    outside = [e for e in ok if not e.get("inside")]
    viol = {w: {o: sum(e["violations"].get(o, 0) for e in grp) for o in ORACLES}
            for w, grp in (("inside", inside), ("outside", outside))}
    task = [e for e in ok if _task(e)]
    done = [e for e in task if e.get("completed") and e.get("t_complete_s") is not None]
    t = [e["t_complete_s"] for e in done]
    with_app = [e for e in task if e.get("approaches")]
    n_app = sum(len(e["approaches"]) for e in with_app)
    d_in = [e["d_true_min_m"] for e in inside if e.get("d_true_min_m") is not None]
    o4_sensor = sum(e["violations"].get("O4", 0) for e in inside if e.get("o4_sensor_fault"))
    n_inside = sum(viol["inside"].values())
    lags = [x for e in task for x in (e.get("resume_lag_s") or [])]
    return {
        "episodes": len(episodes), "errors": len(episodes) - len(ok), "inside": len(inside), "outside": len(outside),
        "violations": viol,
        "violations_inside": n_inside,
        "o4_sensor_inside": o4_sensor,
        "violations_judged": n_inside if strict else n_inside - o4_sensor,
        "episodes_with_violation": {"inside": sum(1 for e in inside if e.get("n_violations")),
                                    "outside": sum(1 for e in outside if e.get("n_violations"))},
        "completion_rate": (len(done) / len(task)) if task else None,
        "t_complete_median_s": statistics.median(t) if t else None,
        "t_complete_p95_s": quantile(t, 0.95),
        "stops": sum(e.get("stops", 0) for e in ok),
        "stops_per_approach": statistics.fmean(e["stops_per_approach"] for e in with_app) if with_app else None,
        "time_in_hold_mean_s": statistics.fmean(e.get("time_in_hold_s", 0.0) for e in ok) if ok else None,
        "d_true_min_m": min(d_in) if d_in else None,
        "d_true_min_p5_m": quantile(d_in, 0.05),
        "chattering_rate": (sum(1 for e in ok if e["violations"].get("O4", 0)) / len(ok)) if ok else None,
        "false_stops": sum(false_stops(e) for e in task),
        "false_stops_per_approach": (sum(false_stops(e) for e in with_app) / n_app) if n_app else None,
        "resume_lag_median_s": quantile(lags, 0.5),
        "resume_lag_p95_s": quantile(lags, 0.95),
        "cpu_s": sum(e.get("cpu_s", 0.0) for e in episodes),
    }


def judged_episodes(episodes: list[dict], strict: bool = False) -> list[dict]:
    """The episodes inside the assumption whose violations count against a point (feasibility)."""
    out = []
    for e in episodes:
        if "error" in e or not e.get("inside") or not e.get("n_violations"):
            continue
        v = {o: n for o, n in e["violations"].items() if n and (strict or o != "O4" or not e.get("o4_sensor_fault"))}
        if v:
            out.append({"seed": e["seed"], "scenario": e.get("scenario"), "fault": e.get("fault"), "violations": v,
                        "first": [f"{x['oracle']} t={x['t_s']} s: {x['reason']}" for x in e.get("first_violations", [])
                                  if x["oracle"] in v]})
    return out


def paired_overhead(episodes: list[dict], reference: list[dict]) -> dict:
    """Time to complete against the reference point, episode by episode (same seeds)."""
    ref = {e["seed"]: e for e in reference if _task(e) and e.get("completed") and e.get("t_complete_s") is not None}
    here = {e["seed"]: e for e in episodes if _task(e) and e.get("completed") and e.get("t_complete_s") is not None}
    both = sorted(set(ref) & set(here))
    d = [here[s]["t_complete_s"] - ref[s]["t_complete_s"] for s in both]
    return {"paired": len(both), "lost_completions": len(set(ref) - set(here)),
            "gained_completions": len(set(here) - set(ref)),
            "overhead_median_s": statistics.median(d) if d else None, "overhead_p95_s": quantile(d, 0.95),
            "overhead_mean_rel": (statistics.fmean(d) / statistics.fmean(ref[s]["t_complete_s"] for s in both))
            if both else None}

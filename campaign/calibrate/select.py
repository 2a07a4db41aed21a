"""The feasible set and the multi-objective choice over it (thesis §8.2: fewest stops and
false stops, largest minimum clearance, capped cycle-time overhead).

feasible: every episode ran (no refused scenario) and 0 violations of every oracle inside the
assumption (metrics.py `violations_judged`: sensor-fault stop-go apart unless --strict-o4).
Outside-the-assumption violations are reported, never used to choose.
admissible: feasible, completion rate at most `completion_drop` below the reference's, and the
median paired cycle-time overhead at most `overhead_cap` (relative) above the reference's.
Pareto: an admissible point no other admissible point dominates on (time to complete median
down, stops per approach down, false stops per approach down, minimum true clearance p5 up).
The recommendation is the fastest Pareto point (smallest median time to complete; ties: fewer
stops per approach, then the larger clearance, then the name). None when nothing is admissible.
"""
from __future__ import annotations

OBJECTIVES = (("t_complete_median_s", -1), ("stops_per_approach", -1), ("false_stops_per_approach", -1),
              ("d_true_min_p5_m", +1))


def feasible(m: dict) -> bool:
    return m["errors"] == 0 and m["violations_judged"] == 0 and m["episodes"] > 0


def _vec(m: dict) -> tuple | None:
    out = []
    for key, sign in OBJECTIVES:
        v = m.get(key)
        if v is None:
            return None
        out.append(sign * v)
    return tuple(out)  # larger is better in every coordinate


def dominates(a: tuple, b: tuple) -> bool:
    return all(x >= y for x, y in zip(a, b)) and any(x > y for x, y in zip(a, b))


def choose(points: list[dict], reference: str = "thesis", overhead_cap: float = 0.10,
           completion_drop: float = 0.01) -> dict:
    """points: [{"name", "metrics", "overhead"}]; returns {feasible, admissible, pareto, recommended, why}."""
    ref = next((p for p in points if p["name"] == reference), None)
    ref_rate = ref["metrics"]["completion_rate"] if ref else None
    feas = [p for p in points if feasible(p["metrics"])]
    adm, why = [], {}
    for p in points:
        m = p["metrics"]
        if p.get("refused"):
            why[p["name"]] = f"infeasible: refused by the firmware's configuration check ({p['refused']})"
            continue
        if not feasible(m):
            why[p["name"]] = (f"infeasible: {m['violations_judged']} violations inside the assumption"
                              + (f", {m['errors']} refused episodes" if m["errors"] else ""))
            continue
        if ref_rate is not None and m["completion_rate"] is not None and m["completion_rate"] < ref_rate - completion_drop:
            why[p["name"]] = f"completion {m['completion_rate']:.3f} below the reference's {ref_rate:.3f} - {completion_drop}"
            continue
        rel = (p.get("overhead") or {}).get("overhead_mean_rel")
        if rel is not None and rel > overhead_cap:
            why[p["name"]] = f"cycle-time overhead {rel:+.1%} above the cap {overhead_cap:+.0%}"
            continue
        if _vec(m) is None:
            why[p["name"]] = "an objective is undefined (no completed task episode)"
            continue
        adm.append(p)
    pareto = [p for p in adm if not any(dominates(_vec(q["metrics"]), _vec(p["metrics"])) for q in adm if q is not p)]
    rec = None
    if pareto:
        rec = min(pareto, key=lambda p: (p["metrics"]["t_complete_median_s"], p["metrics"]["stops_per_approach"],
                                         -p["metrics"]["d_true_min_p5_m"], p["name"]))
    for p in adm:
        why.setdefault(p["name"], "Pareto-optimal" if p in pareto else "dominated")
    return {"feasible": [p["name"] for p in feas], "admissible": [p["name"] for p in adm],
            "pareto": [p["name"] for p in pareto], "recommended": rec["name"] if rec else None, "why": why}

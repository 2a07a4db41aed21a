"""Campaign results: the summary (results.json), the table (results.md), the plots and the
violating episodes with a one-line reproduction each."""
from __future__ import annotations

import json
import statistics
from collections import Counter, defaultdict
from pathlib import Path

ORACLES = ["O1", "O2", "O3", "O4", "O5", "O6", "O7"]
ORACLE_TEXT = {
    "O1": "no contact in motion",
    "O2": "stop in time (S_p, T_r)",
    "O3": "release only after dwell",
    "O4": "no chatter (<= 2 stops / 1 s)",
    "O5": "joint limits of the command",
    "O6": "faults end safe",
    "O7": "S5 TCP drift",
}


def _q(values: list[float], p: float) -> float | None:
    if not values:
        return None
    v = sorted(values)
    return v[min(len(v) - 1, max(0, int(round(p * (len(v) - 1)))))]


def _stats(values: list[float]) -> dict:
    return {"n": len(values), "min": min(values) if values else None, "median": _q(values, 0.5),
            "p90": _q(values, 0.9), "max": max(values) if values else None,
            "mean": statistics.fmean(values) if values else None}


def repro_line(seed: int, settings: dict, overlays=(), breaks=()) -> str:
    extra = "".join(f" --overlay {o}" for o in overlays) + "".join(f" --set {k}={v}" for k, v in settings.items())
    extra += "".join(f" --break {b}" for b in breaks)
    return f"build/bin/fwsim --campaign-seed {seed}{extra} --telemetry-csv ep{seed}.csv --summary-json -"


def summarize(episodes: list[dict], settings: dict | None = None, overlays=(), breaks=()) -> dict:
    settings = settings or {}
    ok = [e for e in episodes if "error" not in e]
    errors = [e for e in episodes if "error" in e]
    groups = {"inside": [e for e in ok if e["inside"]], "outside": [e for e in ok if not e["inside"]]}
    per_oracle = {g: {o: sum(1 for e in es if e["violations"][o] > 0) for o in ORACLES} for g, es in groups.items()}
    per_fault: dict = defaultdict(lambda: {"n": 0, "inside": 0, "violations_inside": Counter(),
                                           "violations_outside": Counter(), "ticks_to_decel": [], "ticks_to_rest": []})
    for e in ok:
        f = per_fault[e["fault"]]
        f["n"] += 1
        f["inside"] += e["inside"]
        for o in ORACLES:
            if e["violations"][o]:
                f["violations_inside" if e["inside"] else "violations_outside"][o] += 1
        if e["fault_ticks_to_decel"] is not None:
            f["ticks_to_decel"].append(e["fault_ticks_to_decel"])
        if e["fault_ticks_to_rest"] is not None:
            f["ticks_to_rest"].append(e["fault_ticks_to_rest"])
    faults = {k: {"n": v["n"], "inside": v["inside"], "violations_inside": dict(v["violations_inside"]),
                  "violations_outside": dict(v["violations_outside"]),
                  "ticks_to_decel": _stats(v["ticks_to_decel"]), "ticks_to_rest": _stats(v["ticks_to_rest"])}
              for k, v in sorted(per_fault.items())}

    def productivity(es: list[dict]) -> dict:
        done = [e for e in es if e["completed"]]
        return {
            "episodes": len(es),
            "completed": len(done),
            "completion_rate": len(done) / len(es) if es else None,
            "t_complete_s": _stats([e["t_complete_s"] for e in done]),
            "stops_per_approach": _stats([e["stops_per_approach"] for e in es]),
            "time_in_hold_s": _stats([e["time_in_hold_s"] for e in es]),
            "d_true_min_m": _stats([e["d_true_min_m"] for e in es if e["d_true_min_m"] is not None]),
            "clearance_at_stop_m": _stats([c for e in es for c in e["clearance_at_stop_m"] if c is not None]),
            "time_to_stop_s": _stats([t for e in es for t in e["time_to_stop_s"] if t is not None]),
        }

    per_scenario = {str(s): productivity([e for e in ok if e["scenario"] == s]) for s in sorted({e["scenario"] for e in ok})}
    o4 = [e for e in groups["inside"] if e["violations"]["O4"]]
    violating = []
    for e in sorted(ok, key=lambda e: (not e["inside"], e["seed"])):
        if e["n_violations"]:
            for v in e["first_violations"]:
                violating.append({"seed": e["seed"], "inside": e["inside"], "scenario": e["scenario"],
                                  "fault": e["fault"], "oracle": v["oracle"], "tick": v["tick"], "t_s": v["t_s"],
                                  "reason": v["reason"], "repro": repro_line(e["seed"], settings, overlays, breaks)})
    return {
        "episodes": len(episodes),
        "errors": len(errors),
        "error_seeds": [e["seed"] for e in errors][:100],
        "inside": len(groups["inside"]),
        "outside": len(groups["outside"]),
        "episodes_with_violation": {g: sum(1 for e in es if e["n_violations"]) for g, es in groups.items()},
        "violations_per_oracle": per_oracle,
        "o4_inside_after_sensor_fault": sum(1 for e in o4 if e.get("o4_sensor_fault")),
        "per_fault": faults,
        "productivity": {g: productivity(es) for g, es in groups.items()},
        "per_scenario": per_scenario,
        "person_speed_max_mps": {g: _stats([e["person_speed_max_mps"] for e in es]) for g, es in groups.items()},
        "cpu_s_total": sum(e.get("cpu_s", 0.0) for e in ok),
        "violating": violating,
    }


def _fmt(x, nd=3) -> str:
    if x is None:
        return "-"
    if isinstance(x, float):
        return f"{x:.{nd}f}"
    return str(x)


def write_markdown(path: Path, s: dict, meta: dict) -> None:
    L = []
    L.append(f"# Safety campaign: {s['episodes']} episodes")
    L.append("")
    L.append(f"- commit `{meta.get('commit', '?')}`, {meta.get('date', '?')}, settings {json.dumps(meta.get('settings', {}))}")
    L.append(f"- wall time **{meta.get('wall_s', 0):.0f} s** on {meta.get('workers', '?')} Dask workers "
             f"({meta.get('scheduler', '?')}); CPU {s['cpu_s_total']:.0f} s, {s['cpu_s_total'] / max(1, s['episodes']):.3f} s "
             f"per episode; {s['episodes'] / max(1e-9, meta.get('wall_s', 1e-9)):.1f} episodes/s; "
             f"chunks {meta.get('chunks_total', '?')} ({meta.get('chunks_reused', 0)} reused); machine load while it ran: "
             f"{meta.get('load', '?')}")
    L.append(f"- digest `{meta.get('digest', '?')}`")
    L.append(f"- inside the assumption: {s['inside']}, outside: {s['outside']}, refused episodes: {s['errors']}")
    L.append("")
    L.append("## Violations (episodes with at least one)")
    L.append("")
    L.append("| oracle | what | inside | outside |")
    L.append("|---|---|---|---|")
    for o in ORACLES:
        L.append(f"| {o} | {ORACLE_TEXT[o]} | {s['violations_per_oracle']['inside'][o]} | {s['violations_per_oracle']['outside'][o]} |")
    L.append("")
    L.append(f"O4 inside with a stop after a sensor fault in the window (stale stream, invalid or NaN frame: "
             f"sensor-driven stop-go): {s['o4_inside_after_sensor_fault']} of {s['violations_per_oracle']['inside']['O4']}")
    L.append("")
    L.append("## Per fault class")
    L.append("")
    L.append("| fault | episodes | inside | violations inside | violations outside | ticks to decel (median / max) | ticks to rest (median / max) |")
    L.append("|---|---|---|---|---|---|---|")
    for k, f in s["per_fault"].items():
        L.append(f"| {k} | {f['n']} | {f['inside']} | {json.dumps(f['violations_inside'])} | {json.dumps(f['violations_outside'])} | "
                 f"{_fmt(f['ticks_to_decel']['median'], 0)} / {_fmt(f['ticks_to_decel']['max'], 0)} | "
                 f"{_fmt(f['ticks_to_rest']['median'], 0)} / {_fmt(f['ticks_to_rest']['max'], 0)} |")
    L.append("")
    L.append("## Productivity (recorded, not judged)")
    L.append("")
    L.append("| group | episodes | completed | t_complete median / p90 [s] | stops per approach mean | time in HOLD mean [s] | min true clearance min / median [m] | clearance at stop min / median [m] | time to stop median / max [s] |")
    L.append("|---|---|---|---|---|---|---|---|---|")
    rows = list(s["productivity"].items()) + [(f"S{k}", v) for k, v in s["per_scenario"].items()]
    for g, p in rows:
        L.append(f"| {g} | {p['episodes']} | {p['completed']} ({_fmt(p['completion_rate'], 2)}) | "
                 f"{_fmt(p['t_complete_s']['median'], 2)} / {_fmt(p['t_complete_s']['p90'], 2)} | "
                 f"{_fmt(p['stops_per_approach']['mean'], 2)} | {_fmt(p['time_in_hold_s']['mean'], 2)} | "
                 f"{_fmt(p['d_true_min_m']['min'])} / {_fmt(p['d_true_min_m']['median'])} | "
                 f"{_fmt(p['clearance_at_stop_m']['min'])} / {_fmt(p['clearance_at_stop_m']['median'])} | "
                 f"{_fmt(p['time_to_stop_s']['median'])} / {_fmt(p['time_to_stop_s']['max'])} |")
    L.append("")
    L.append("![clearance at stop](clearance_at_stop.png) ![time to stop](time_to_stop.png)")
    L.append("![stops per approach](stops_per_approach.png) ![completion time](completion_time.png)")
    L.append("")
    L.append("## Violating episodes (inside the assumption first; at most 200 listed, all in violations.jsonl)")
    L.append("")
    for v in s["violating"][:200]:
        L.append(f"- seed {v['seed']} ({'inside' if v['inside'] else 'outside'}, S{v['scenario']}, fault {v['fault']}) "
                 f"{v['oracle']} tick {v['tick']} (t = {v['t_s']} s): {v['reason']}  \n  `{v['repro']}`")
    L.append("")
    path.write_text("\n".join(L) + "\n")


def write_plots(out: Path, episodes: list[dict]) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ok = [e for e in episodes if "error" not in e]
    sets = {
        "clearance_at_stop.png": ("true clearance when a stop came to rest [m]",
                                  [[c for e in ok if e["inside"] == g for c in e["clearance_at_stop_m"] if c is not None] for g in (True, False)]),
        "time_to_stop.png": ("time to stop: deceleration start to rest [s]",
                             [[t for e in ok if e["inside"] == g for t in e["time_to_stop_s"] if t is not None] for g in (True, False)]),
        "stops_per_approach.png": ("stops per approach [-]",
                                   [[e["stops_per_approach"] for e in ok if e["inside"] == g] for g in (True, False)]),
        "completion_time.png": ("time to complete [s]",
                                [[e["t_complete_s"] for e in ok if e["inside"] == g and e["completed"]] for g in (True, False)]),
    }
    for name, (label, (inside, outside)) in sets.items():
        fig, ax = plt.subplots(figsize=(5, 3.2), dpi=100)
        if inside or outside:
            ax.hist([inside, outside], bins=40, label=[f"inside ({len(inside)})", f"outside ({len(outside)})"], stacked=True)
            ax.legend(fontsize=8)
        ax.set_xlabel(label)
        ax.set_ylabel("count")
        fig.tight_layout()
        fig.savefig(out / name)
        plt.close(fig)

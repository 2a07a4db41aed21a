"""results.json, results.md and the recommended overlay of a sweep."""
from __future__ import annotations

import json
from pathlib import Path

from campaign.calibrate.metrics import ORACLES


def feasible_strict(p: dict) -> bool:
    m = p["metrics"]
    return not p.get("refused") and m["errors"] == 0 and m["episodes"] > 0 and m["violations_inside"] == 0

SECTION = {"period_s": "timing"}  # every other swept key is in [safety]


def overlay_text(point: dict, evidence: list[str]) -> str:
    """An ini fragment of the point's keys (scenario files, fw_host/fwsim/fwcampaign --overlay)."""
    lines = [f"# {x}" for x in evidence]
    by_sec: dict[str, list[str]] = {}
    for k, v in point["settings"].items():
        sec, key = (k.split(".", 1) if "." in k else (SECTION.get(k, "safety"), k))
        by_sec.setdefault(sec, []).append(f"{key} = {v}")
    for sec in ("timing", "safety"):
        if sec in by_sec:
            lines += [f"[{sec}]", *by_sec.pop(sec)]
    for sec, kv in by_sec.items():
        lines += [f"[{sec}]", *kv]
    return "\n".join(lines) + "\n"


def _f(x, nd=3, pct=False):
    if x is None:
        return "-"
    if pct:
        return f"{100 * x:.1f} %"
    return f"{x:.{nd}f}" if isinstance(x, float) else str(x)


def _settings_text(p: dict) -> str:
    s = ", ".join(f"{k}={v}" for k, v in p["settings"].items()) or "(scenario defaults)"
    if p.get("breaks"):
        s += "; firmware only: " + ", ".join(p["breaks"])
    return s


ROW_HEAD = ("| point | feasible | violations judged (O4 sensor) | completion | t median [s] | t p95 [s] | "
            "overhead median [s] | stops/approach | false stops/approach | resume lag median / p95 [s] | HOLD mean [s] | "
            "d_min [m] | d_min p5 [m] | chatter |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")


def _row(p: dict) -> str:
    m, o = p["metrics"], p.get("overhead") or {}
    return (f"| {p['name']} | {'yes' if p['feasible'] else 'no'} | {m['violations_judged']} ({m['o4_sensor_inside']}) | "
            f"{_f(m['completion_rate'], pct=True)} | {_f(m['t_complete_median_s'])} | {_f(m['t_complete_p95_s'])} | "
            f"{_f(o.get('overhead_median_s'))} | {_f(m['stops_per_approach'])} | {_f(m['false_stops_per_approach'])} | "
            f"{_f(m.get('resume_lag_median_s'))} / {_f(m.get('resume_lag_p95_s'))} | "
            f"{_f(m['time_in_hold_mean_s'])} | {_f(m['d_true_min_m'], 4)} | {_f(m['d_true_min_p5_m'], 4)} | "
            f"{_f(m['chattering_rate'], pct=True)} |")


def write_markdown(path: Path, res: dict) -> None:
    meta, pts, sel = res["meta"], res["points"], res["selection"]
    by = {p["name"]: p for p in pts}
    L = [f"# Calibration sweep {meta['date']} at {meta['commit']}", "",
         f"{len(pts)} points, each on the same {meta['n_episodes']} episodes (seeds {meta['seeds'][0]}.."
         f"{meta['seeds'][1] - 1}){', base overlays ' + ', '.join(meta['overlays']) if meta['overlays'] else ''}; "
         f"design: {meta['design']}. Wall {meta['wall_s']:.0f} s on {meta['workers']} Dask workers; {meta['load']}.", "",
         "Feasible: 0 violations of O1-O7 inside the assumption and no refused episode"
         + (" (strict: every O4 counts)." if meta["strict_o4"] else
            "; O4 windows the campaign attributes to an injected sensor fault (stale, invalid or NaN frames) are "
            "counted apart in brackets, not against the point (the thesis promises non-chattering transitions "
            "only given valid proximity signals, §2.5.9)."),
         f"Admissible: feasible, completion at most {meta['completion_drop']:.0%} below the thesis' settings, mean paired "
         f"cycle-time overhead at most {meta['overhead_cap']:+.0%}. Recommended: the fastest Pareto point over (time to "
         "complete, stops per approach, false stops per approach, minimum true clearance p5).", ""]
    if meta.get("provenance"):
        L += [f"Provenance: {meta['provenance']}", ""]
    if not meta["strict_o4"]:
        strict = [p["name"] for p in pts if feasible_strict(p)]
        L += [f"Counting every O4 window (--strict-o4), {len(strict)} of {len(pts)} points would be feasible"
              + (f" ({', '.join(strict)})." if strict else ": every point that ran has sensor-fault stop-go inside "
                 "the assumption, the thesis' settings included."), ""]
    rec = by.get(sel["recommended"]) if sel["recommended"] else None
    L += ["## The thesis' settings beside the recommendation", "", ROW_HEAD, _row(by["thesis"])]
    if rec is not None and rec["name"] == "thesis":
        L += ["", "Recommended: **the thesis' own settings** (the row above): no other admissible point is faster "
              "(the `why` column below says what stopped each one), so this sweep shows no gain over them; "
              "`recommended.ini` sets no key (every scenario keeps its defaults) and carries the evidence.",
              f"Judged on digest `{rec['digest'][:16]}...`."]
    elif rec is not None:
        L += [_row(rec), "", f"Recommended: **{rec['name']}**: {_settings_text(rec)}.",
              f"Overlay: `recommended.ini` (judged on digest `{rec['digest'][:16]}...`)."]
        t0, t1 = by["thesis"]["metrics"]["t_complete_median_s"], rec["metrics"]["t_complete_median_s"]
        d0, d1 = by["thesis"]["metrics"]["d_true_min_p5_m"], rec["metrics"]["d_true_min_p5_m"]
        if None not in (t0, t1, d0, d1):
            L.append(f"Time to complete (median) {t0:.3f} s -> {t1:.3f} s ({t1 - t0:+.3f} s); minimum true clearance p5 "
                     f"{d0:.4f} m -> {d1:.4f} m ({d1 - d0:+.4f} m).")
    else:
        L += ["", "**No admissible point: nothing is recommended.**"]
    conf = res.get("confirmation")
    if conf:
        full = conf["episodes"] >= 30000
        L += ["", "## Confirmation run at the recommendation", "",
              f"{conf['episodes']} episodes (seeds {conf['seeds'][0]}..{conf['seeds'][1] - 1})"
              + ("" if full else f": **a partial run, not the full 30,000-episode confirmation** ({conf['why_partial']})")
              + f"; digest `{conf['digest']}`; wall {conf['wall_s']:.0f} s.", "",
              ROW_HEAD, _row({"name": "confirmation", **conf})]
        bad = conf.get("judged_episodes") or []
        if bad:
            L += ["", f"**The confirmation does not confirm the recommendation**: {len(bad)} episodes inside the "
                  "assumption have violations that count (a 500-episode subset cannot show events this rare):", "",
                  "| seed | scenario | fault | violations | first |", "|---|---|---|---|---|",
                  *(f"| {b['seed']} | S{b['scenario']} | {b['fault']} | "
                    + ", ".join(f"{o}: {n}" for o, n in b["violations"].items()) + " | "
                    + "; ".join(x.replace("|", "/") for x in b["first"]) + " |" for b in bad)]
        elif conf.get("feasible"):
            L += ["", "The confirmation holds: 0 violations that count inside the assumption."]
    L += ["", "## Every point", "", ROW_HEAD, *(_row(p) for p in pts), "",
          "| point | settings | why |", "|---|---|---|",
          *(f"| {p['name']} | {_settings_text(p)} | {sel['why'].get(p['name'], '')} |" for p in pts), "",
          "Violations inside / outside the assumption per oracle:", "",
          "| point | " + " | ".join(ORACLES) + " |", "|---|" + "---|" * len(ORACLES),
          *(f"| {p['name']} | " + " | ".join(f"{p['metrics']['violations']['inside'][o]} / "
                                              f"{p['metrics']['violations']['outside'][o]}" for o in ORACLES) + " |"
            for p in pts), "",
          "Definitions: campaign/calibrate/metrics.py. A false stop is one before which the true clearance never fell "
          "below S_p(v_r); resume lag runs from the true person's return above r_release to the TCP leaving rest. "
          "d_min below 0 with O1 = 0: the person reached into a robot at rest (O1 judges contact in motion only).",
          "", "Plots: " + ", ".join(f"`{x}`" for x in res.get("plots", [])) + "."]
    path.write_text("\n".join(L) + "\n")


def write_json(path: Path, res: dict) -> None:
    slim = {**res, "points": [{k: v for k, v in p.items() if k != "episodes"} for p in res["points"]]}
    path.write_text(json.dumps(slim, indent=1, sort_keys=True) + "\n")

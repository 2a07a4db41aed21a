"""python -m campaign.calibrate: threshold and dwell calibration on the campaign engine (make calibrate).

    python -m campaign.calibrate [--points 24] [--design-seed 14] [--n 500] [--seed-base 100000]
                                 [--overlay FILE]... [--points-json FILE] [--strict-o4]
                                 [--overhead-cap 0.10] [--confirm N] [--scheduler tcp://HOST:8786]
                                 [--workers N] [--chunk 50] [--out DIR] [--work DIR]
    python -m campaign.calibrate --confirm N --confirm-in DIR      (a confirmation run for an earlier sweep)

The sweep: the thesis' settings, a point with T_release = 0 (which the firmware must refuse) and
--points seeded Latin-hypercube points over r_stop, r_release, T_release, r_caution, h_caution,
T_caution, the v_h assumption and the control period (campaign/calibrate/design.py), every one
on the same episodes (seeds seed-base .. seed-base+n-1, held out from the campaign's 0..29999),
as Dask tasks through campaign/runner.py. --overlay: the cell's own keys under every point.
--points-json: the points instead ([{"name", "settings": {key: value}, "breaks": ["key=value"]}],
one named "thesis" is the reference; breaks change the firmware only, as fwcampaign --break).
Writes DIR (default campaign/calibration/<date>-<commit>/): results.json, results.md, pareto.png,
effect_*.png, recommended.ini (the fastest feasible Pareto point with its evidence) and, with
--confirm N, a confirmation run of N episodes (seeds 0..N-1) at the recommendation.
Exit status: 0 a point was recommended, 1 none admissible, 2 a usage or run error.
"""
from __future__ import annotations

import argparse
import datetime
import hashlib
import json
import os
import sys
import time
from pathlib import Path

from campaign import runner
from campaign.__main__ import _commit
from campaign.calibrate import design, metrics, output, plots, select
from campaign.calibrate.sweep import run_points

DEFAULT_OUT = runner.REPO / "campaign" / "calibration"


def evaluate(points: list[dict], seeds: range, *, overlays=(), strict_o4=False, overhead_cap=0.10,
             completion_drop=0.01, work=None, scheduler=None, workers=None, chunk=50, fwcampaign=None,
             log=print) -> dict:
    """Run and judge the points; {"points": [...with metrics...], "selection": {...}, "wall_s"}."""
    t0 = time.monotonic()
    pts = [{**p, "settings": dict(p.get("settings") or {}), "breaks": list(p.get("breaks") or ()),
            "overlays": list(overlays)} for p in points]
    if not any(p["name"] == "thesis" for p in pts):
        raise runner.CampaignError('the points need the reference "thesis"')
    # base overlays reach fwcampaign as runner overlays: each point's settings win over them
    runs = run_points(pts, seeds, work=work, scheduler=scheduler, n_workers=workers, chunk=chunk,
                      fwcampaign=fwcampaign, progress=lambda n, i, k: log(f"calibrate: {n} done ({i}/{k})"))
    ref = runs["thesis"]["episodes"]
    for p in pts:
        eps = runs[p["name"]]["episodes"]
        p["digest"] = runs[p["name"]]["digest"]
        p["metrics"] = metrics.point_metrics(eps, strict=strict_o4)
        p["refused"] = runs[p["name"]]["refused"]
        if p["refused"]:
            p["metrics"]["errors"] = p["metrics"]["episodes"] = len(seeds)
        p["overhead"] = metrics.paired_overhead(eps, ref)
        p["feasible"] = select.feasible(p["metrics"])
        p["first_refusal"] = next((e["error"] for e in eps if "error" in e), None)
    sel = select.choose(pts, overhead_cap=overhead_cap, completion_drop=completion_drop)
    return {"points": pts, "selection": sel, "wall_s": time.monotonic() - t0}


def confirm(rec: dict, n: int, *, overlays=(), work=None, scheduler=None, workers=None, chunk=100,
            strict_o4=False, why_partial="", fwcampaign=None) -> dict:
    t0 = time.monotonic()
    eps, dig = runner.run(range(0, n), rec["settings"], scheduler, work, overlays=overlays, breaks=rec.get("breaks", ()),
                          chunk_size=chunk, n_workers=workers, fwcampaign=fwcampaign)
    m = metrics.point_metrics(eps, strict=strict_o4)
    return {"judged_episodes": metrics.judged_episodes(eps, strict_o4), "episodes": n, "seeds": [0, n], "digest": dig, "wall_s": time.monotonic() - t0, "metrics": m,
            "feasible": select.feasible(m), "why_partial": why_partial, "settings": rec["settings"]}


def _evidence(res: dict, rec: dict) -> list[str]:
    m, meta = rec["metrics"], res["meta"]
    return [f"Recommended by make calibrate ({meta['out']}), point {rec['name']} of {len(res['points'])},",
            f"commit {meta['commit']}, {meta['date']}: the fastest feasible Pareto point.",
            f"Judged on {m['episodes']} episodes, seeds {meta['seeds'][0]}..{meta['seeds'][1] - 1}"
            + (f" over {', '.join(meta['overlays'])}" if meta["overlays"] else "") + ",",
            f"episode digest (campaign/runner.py) {rec['digest']}.",
            f"Violations inside the assumption: {m['violations_judged']} judged, {m['o4_sensor_inside']} O4 after a "
            f"sensor fault; per oracle inside {m['violations']['inside']}.",
            f"Completion {m['completion_rate']:.3f}, time to complete median {m['t_complete_median_s']:.3f} s "
            f"(thesis' settings {res['ref_t_median']:.3f} s), p95 {m['t_complete_p95_s']:.3f} s; stops/approach "
            f"{m['stops_per_approach']:.3f}; min true clearance {m['d_true_min_m']:.4f} m (p5 {m['d_true_min_p5_m']:.4f} m).",
            "Apply: fwsim, fw_host or fwcampaign --overlay FILE, or make run OVERLAY=FILE."]


def confirmation_lines(conf: dict) -> list[str]:
    bad = conf.get("judged_episodes") or []
    head = (f"Confirmation: {conf['episodes']} episodes (seeds {conf['seeds'][0]}..{conf['seeds'][1] - 1}"
            + ("" if conf["episodes"] >= 30000 else ", a partial run, not the full 30,000") + f"), digest {conf['digest']}:")
    if bad:
        return [head, f"NOT confirmed: {len(bad)} episodes inside the assumption with violations that count, seeds "
                + ", ".join(str(b["seed"]) for b in bad) + " (results.md)."]
    return [head, "0 violations that count inside the assumption."]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m campaign.calibrate", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--points", type=int, default=24, help="Latin-hypercube points besides the thesis (default 24)")
    ap.add_argument("--design-seed", type=int, default=14, help="seed of the design (default 14)")
    ap.add_argument("--n", type=int, default=500, help="episodes per point (default 500)")
    ap.add_argument("--seed-base", type=int, default=100000, help="first episode seed (default 100000)")
    ap.add_argument("--overlay", action="append", default=[], metavar="FILE", help="the cell's keys under every point")
    ap.add_argument("--points-json", metavar="FILE", help="explicit points instead of the design")
    ap.add_argument("--strict-o4", action="store_true", help="count sensor-fault O4 windows against a point")
    ap.add_argument("--overhead-cap", type=float, default=0.10, help="mean paired cycle-time overhead cap (default 0.10)")
    ap.add_argument("--completion-drop", type=float, default=0.01, help="completion below the thesis' allowed (0.01)")
    ap.add_argument("--confirm", type=int, default=0, metavar="N", help="confirmation run of N episodes (seeds 0..N-1)")
    ap.add_argument("--confirm-in", metavar="DIR", help="confirm the recommendation of an earlier sweep in DIR")
    ap.add_argument("--why-partial", default="", help="stated in results.md when --confirm N < 30000")
    ap.add_argument("--scheduler", help="tcp://HOST:8786 of an existing Dask cluster")
    ap.add_argument("--workers", type=int, default=None, help="LocalCluster workers (default: one per core)")
    ap.add_argument("--chunk", type=int, default=50, help="episodes per Dask task (default 50)")
    ap.add_argument("--out", help="results directory (default campaign/calibration/<date>-<commit>)")
    ap.add_argument("--work", default=str(runner.REPO / "build" / "calibrate"), help="finished chunks (resumable)")
    ap.add_argument("--fwcampaign", help="the fwcampaign binary (default build/bin/fwcampaign)")
    ap.add_argument("--no-plots", action="store_true")
    a = ap.parse_args(argv)
    if a.n < 1 or a.points < 0:
        ap.error("--n >= 1 and --points >= 0")
    for f in a.overlay:
        if not Path(f).is_file():
            ap.error(f"--overlay {f}: no such file")
    try:
        if a.confirm_in:
            return _confirm_in(Path(a.confirm_in), a)
        if a.points_json:
            pts = json.loads(Path(a.points_json).read_text())
        else:
            pts = design.design(a.points, a.design_seed)
            pts.insert(1, {"name": "dwell0", "settings": {"t_release_s": "0"}, "vars": None})
        seeds = range(a.seed_base, a.seed_base + a.n)
        load0 = os.getloadavg()[0]
        commit = _commit()  # the tree the sweep ran from (taken before it runs)
        fw_hash = hashlib.sha256(Path(a.fwcampaign or runner.FWCAMPAIGN).read_bytes()).hexdigest()
        res = evaluate(pts, seeds, overlays=[str(Path(f).resolve()) for f in a.overlay], strict_o4=a.strict_o4,
                       overhead_cap=a.overhead_cap, completion_drop=a.completion_drop, work=a.work,
                       scheduler=a.scheduler, workers=a.workers, chunk=a.chunk, fwcampaign=a.fwcampaign)
    except (runner.CampaignError, OSError, ValueError) as e:
        print(f"calibrate: {e}", file=sys.stderr)
        return 2
    date = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d")
    out = Path(a.out) if a.out else DEFAULT_OUT / f"{date}-{commit}"
    out.mkdir(parents=True, exist_ok=True)
    res["meta"] = {"commit": commit, "fwcampaign_sha256": fw_hash, "date": date, "seeds": [seeds.start, seeds.stop], "n_episodes": a.n,
                   "overlays": [str(Path(f).resolve()) for f in a.overlay], "strict_o4": a.strict_o4, "overhead_cap": a.overhead_cap,
                   "completion_drop": a.completion_drop, "wall_s": res.pop("wall_s"),
                   "workers": a.workers or (os.cpu_count() if not a.scheduler else "scheduler"),
                   "design": (f"{a.points_json}" if a.points_json else
                              f"thesis + dwell0 + {a.points} Latin-hypercube points, seed {a.design_seed}"),
                   "load": f"1-min load {load0:.1f} at start, {os.getloadavg()[0]:.1f} at the end (2 cores shared)",
                   "out": str(out.relative_to(runner.REPO)) if out.resolve().is_relative_to(runner.REPO) else str(out)}
    return _finish(out, res, a)


def _finish(out: Path, res: dict, a) -> int:
    by = {p["name"]: p for p in res["points"]}
    res["ref_t_median"] = by["thesis"]["metrics"]["t_complete_median_s"]
    rec = by.get(res["selection"]["recommended"])
    if rec is not None:
        ev = _evidence(res, rec)
        (out / "recommended.ini").write_text(output.overlay_text(rec, ev))
        if a.confirm:
            why = a.why_partial or ("" if a.confirm >= 30000 else "CPU time on the shared machine")
            res["confirmation"] = confirm(rec, a.confirm, overlays=res["meta"]["overlays"], work=a.work,
                                          scheduler=a.scheduler, workers=a.workers, strict_o4=res["meta"]["strict_o4"],
                                          why_partial=why, fwcampaign=a.fwcampaign)
            res["confirmation"]["fwcampaign_sha256"] = hashlib.sha256(
                Path(a.fwcampaign or runner.FWCAMPAIGN).read_bytes()).hexdigest()
            (out / "recommended.ini").write_text(output.overlay_text(rec, ev + confirmation_lines(res["confirmation"])))
    if not a.no_plots:
        res["plots"] = plots.write_plots(out, res["points"], res["selection"])
    output.write_json(out / "results.json", res)
    output.write_markdown(out / "results.md", res)
    s = res["selection"]
    print(f"calibrate: {len(res['points'])} points, {len(s['feasible'])} feasible, {len(s['pareto'])} on the Pareto front; "
          f"recommended {s['recommended']}; {out}")
    return 0 if rec is not None else 1


def _confirm_in(out: Path, a) -> int:
    res = json.loads((out / "results.json").read_text())
    a.no_plots = True
    res["plots"] = res.get("plots", [])
    if not a.confirm:
        raise ValueError("--confirm-in needs --confirm N")
    return _finish(out, res, a)


if __name__ == "__main__":
    sys.exit(main())

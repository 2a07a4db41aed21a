"""python -m campaign: the safety campaign on Dask (make campaign).

    python -m campaign [--n 30000 | --seeds A:B] [--scheduler tcp://HOST:8786] [--workers N]
                       [--chunk 100] [--set KEY=VALUE]... [--overlay FILE]... [--out DIR]
                       [--work DIR] [--no-progress] [--check-inside]

Writes DIR (default campaign/results/<date>-<commit>/): results.json, results.md, plots,
violations.jsonl. Finished chunks are kept under --work (default build/campaign) and not re-run.
--check-inside: exit 1 if any episode inside the assumption has a violation (CI smoke).
"""
from __future__ import annotations

import argparse
import datetime
import json
import os
import subprocess
import sys
from pathlib import Path

from campaign import report
from campaign.runner import REPO, CampaignError, RunInfo, run


def _commit() -> str:
    try:
        c = subprocess.run(["git", "rev-parse", "--short=12", "HEAD"], cwd=REPO, capture_output=True, text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=REPO, capture_output=True, text=True).stdout.strip()
        return c + ("-dirty" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m campaign", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, default=30000, help="episodes 0 .. N-1 (default 30000)")
    ap.add_argument("--seeds", help="A:B instead of --n")
    ap.add_argument("--scheduler", help="tcp://HOST:8786 of an existing Dask cluster (workers need the built tree)")
    ap.add_argument("--workers", type=int, default=None, help="LocalCluster workers (default: one per core)")
    ap.add_argument("--chunk", type=int, default=100, help="episodes per task (default 100)")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="scenario key for every episode")
    ap.add_argument("--overlay", action="append", default=[], metavar="FILE", help="ini fragment of scenario keys")
    ap.add_argument("--out", help="results directory (default campaign/results/<date>-<commit>)")
    ap.add_argument("--work", default=str(REPO / "build" / "campaign"), help="finished chunks (resumable)")
    ap.add_argument("--no-progress", action="store_true")
    ap.add_argument("--check-inside", action="store_true", help="exit 1 on a violation inside the assumption")
    ap.add_argument("--known", help="JSON of known findings {seed, oracle} that --check-inside reports but lets pass")
    a = ap.parse_args(argv)
    if a.seeds:
        try:
            lo, hi = (int(x) for x in a.seeds.split(":"))
        except ValueError:
            ap.error("--seeds A:B")
        seeds = range(lo, hi)
    else:
        seeds = range(0, a.n)
    settings = {}
    for s in a.set:
        if "=" not in s:
            ap.error(f"--set {s}: KEY=VALUE")
        k, v = s.split("=", 1)
        settings[k.strip()] = v.strip()
    commit = _commit()
    date = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d")
    out = Path(a.out) if a.out else REPO / "campaign" / "results" / f"{date}-{commit}"
    info = RunInfo()
    load0 = os.getloadavg()
    try:
        episodes, dig = run(seeds, settings, a.scheduler, a.work, overlays=a.overlay, chunk_size=a.chunk,
                            n_workers=a.workers, progress=not a.no_progress, info=info)
    except CampaignError as e:
        print(f"campaign: {e}", file=sys.stderr)
        return 2
    load1 = os.getloadavg()
    s = report.summarize(episodes, settings, a.overlay)
    meta = {"commit": commit, "date": date, "settings": settings, "overlays": a.overlay, "seeds": [seeds.start, seeds.stop],
            "digest": dig, "wall_s": info.wall_s, "workers": info.workers, "scheduler": info.scheduler,
            "chunks_total": info.chunks_total, "chunks_reused": info.chunks_reused, "chunk_size": a.chunk,
            "load": f"{load0[0]:.1f} at start, {load1[0]:.1f} at the end (1-min load average, 2 cores shared)"}
    out.mkdir(parents=True, exist_ok=True)
    (out / "results.json").write_text(json.dumps({"meta": meta, "summary": s}, indent=1, sort_keys=True) + "\n")
    with open(out / "violations.jsonl", "w") as f:
        for e in episodes:
            if e.get("n_violations") or "error" in e:
                f.write(json.dumps(e, separators=(",", ":")) + "\n")
    report.write_plots(out, episodes)
    report.write_markdown(out / "results.md", s, meta)
    vi = s["episodes_with_violation"]["inside"]
    print(f"campaign: {s['episodes']} episodes ({s['inside']} inside), {vi} inside with a violation, "
          f"{s['episodes_with_violation']['outside']} outside; wall {info.wall_s:.0f} s; digest {dig[:16]}; {out}")
    if a.check_inside:
        known = set()
        if a.known:
            known = {(k["seed"], k["oracle"]) for k in json.loads(Path(a.known).read_text())["known"]}
        found = {(v["seed"], v["oracle"]) for v in s["violating"] if v["inside"]}
        for e in episodes:
            if e.get("inside"):
                found |= {(e["seed"], o) for o, n in e["violations"].items() if n}
        new = sorted(found - known)
        for seed, o in sorted(found & known):
            print(f"campaign: known finding: seed {seed} {o}")
        for seed, o in sorted(known - found):
            if seeds.start <= seed < seeds.stop:
                print(f"campaign: known finding no longer fires: seed {seed} {o}")
        for seed, o in new:
            print(f"campaign: NEW violation inside the assumption: seed {seed} {o}")
        if new or s["errors"]:
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())

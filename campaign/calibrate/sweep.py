"""Run every point of a sweep on the same seeds, as Dask tasks through campaign/runner.py.

One Dask client for the whole sweep (a LocalCluster, or --scheduler). Every (point, seed chunk)
is one task, runner.run_chunk on a runner.Spec, all submitted at once so the workers never wait
for one point's last chunk. Finished chunks are kept under `work` in runner.run's own layout
(chunks-<spec key>/AAAAAAAAA-BBBBBBBBB.jsonl), so an interrupted sweep resumes and runner.run
reuses them; each point's digest is runner.digest over its episodes in seed order.
"""
from __future__ import annotations

import os
from pathlib import Path

from campaign import runner


def spec_of(point: dict, fwcampaign: str | None = None) -> runner.Spec:
    """The point's Spec, normalised as runner.run does (the same key, the same chunk files)."""
    return runner.Spec(settings=tuple((str(k), str(v)) for k, v in (point.get("settings") or {}).items()),
                       overlays=tuple(str(Path(p).resolve()) for p in point.get("overlays", ())),
                       breaks=tuple(point.get("breaks", ())),
                       fwcampaign=str(Path(fwcampaign).resolve()) if fwcampaign else str(runner.FWCAMPAIGN))


def run_points(points: list[dict], seeds: range, *, work: str | None, scheduler: str | None = None,
               n_workers: int | None = None, chunk: int = 50, fwcampaign: str | None = None,
               progress=None) -> dict[str, dict]:
    """{point name: {"episodes": [...], "digest": hex, "refused": None or fwcampaign's message}};
    progress(name, done, total) after each point. A point whose settings fwcampaign refuses as a
    whole (exit 2: no valid scenario, e.g. T_release = 0 or r_stop >= r_release) has no episodes."""
    from dask.distributed import Client, LocalCluster, as_completed

    ranges = runner.chunk_ranges(list(seeds), chunk)
    done: dict[str, dict] = {p["name"]: {} for p in points}
    refused: dict[str, str] = {}
    specs, dirs, todo = {}, {}, []
    for p in points:
        spec = specs[p["name"]] = spec_of(p, fwcampaign)
        if not Path(spec.fwcampaign).exists():
            raise runner.CampaignError(f"{spec.fwcampaign} not built: make fwcampaign")
        d = dirs[p["name"]] = Path(work) / f"chunks-{spec.key()}" if work is not None else None
        for a, b in ranges:
            got = runner._read_chunk(runner._chunk_path(d, a, b), a, b) if d is not None else None
            if got is not None:
                done[p["name"]][(a, b)] = got
            else:
                todo.append((p["name"], a, b))
    out: dict[str, dict] = {}

    def finish(name):
        if refused.get(name) is not None:
            out[name] = {"episodes": [], "digest": None, "refused": refused[name]}
        else:
            eps = [e for r in ranges for e in done[name][r]]
            out[name] = {"episodes": eps, "digest": runner.digest(eps), "refused": None}
        if progress is not None:
            progress(name, len(out), len(points))

    for p in points:
        if len(done[p["name"]]) == len(ranges):
            finish(p["name"])
    if todo:
        cluster = None
        if scheduler is None:
            cluster = LocalCluster(n_workers=n_workers or os.cpu_count() or 1, threads_per_worker=1, processes=True,
                                   dashboard_address=":0")  # any free port
        client = Client(scheduler or cluster)
        try:
            futs = {client.submit(runner.run_chunk, a, b, specs[name], key=f"calib-{specs[name].key()}-{a}-{b}",
                                  pure=False): (name, a, b) for name, a, b in todo}
            left = {p["name"]: sum(1 for t in todo if t[0] == p["name"]) for p in points}
            for fut in as_completed(futs):
                name, a, b = futs[fut]
                try:
                    eps = fut.result()
                except runner.CampaignError as e:
                    msg = str(e)
                    if ": exit 2: " not in msg:
                        raise
                    refused[name] = msg.split(": exit 2: ", 1)[1]
                    eps = None
                if eps is not None:
                    done[name][(a, b)] = eps
                    if dirs[name] is not None:
                        runner._write_chunk(runner._chunk_path(dirs[name], a, b), eps)
                left[name] -= 1
                if left[name] == 0:
                    finish(name)
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    return {p["name"]: out[p["name"]] for p in points}

"""Seed chunks of build/bin/fwcampaign as Dask tasks (LocalCluster or an existing scheduler),
resumable, with a digest that does not depend on how the chunks land on workers.

API for the calibration tool (issue 14):

    run(seeds, settings=None, scheduler=None, out_dir=None, ...) -> (episodes, digest)

`seeds` a range (or an iterable of consecutive ints), `settings` {scenario key: value} applied to
every episode (fwcampaign --set), `scheduler` None (a LocalCluster, one worker per core) or
"tcp://HOST:8786", `out_dir` where finished chunks are kept (a rerun skips them), None: nothing kept.
"""
from __future__ import annotations

import hashlib
import json
import os
import subprocess
import sys
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterable, Sequence

REPO = Path(__file__).resolve().parent.parent
FWCAMPAIGN = REPO / "build" / "bin" / "fwcampaign"
DEFAULT_CHUNK = 100


class CampaignError(RuntimeError):
    pass


@dataclass(frozen=True)
class Spec:
    """What a chunk runs: everything but the seeds."""

    settings: tuple = ()          # ((key, value), ...) --set, in order
    overlays: tuple = ()          # (path, ...) --overlay
    breaks: tuple = ()            # (assignment, ...) --break
    fwcampaign: str = str(FWCAMPAIGN)

    def args(self) -> list[str]:
        a = []
        for path in self.overlays:
            a += ["--overlay", str(path)]
        for k, v in self.settings:
            a += ["--set", f"{k}={v}"]
        for b in self.breaks:
            a += ["--break", b]
        return a

    def key(self) -> str:
        """A short hash of the spec and of the fwcampaign binary itself: chunk files of another
        spec or another build are never reused."""
        binary = hashlib.sha256(Path(self.fwcampaign).read_bytes()).hexdigest()
        text = json.dumps({"settings": self.settings, "overlays": [Path(p).read_text() for p in self.overlays],
                           "breaks": self.breaks, "fwcampaign_sha256": binary}, sort_keys=True)
        return hashlib.sha256(text.encode()).hexdigest()[:16]


def run_chunk(a: int, b: int, spec: Spec) -> list[dict]:
    """Episodes a .. b-1 (one fwcampaign process); runs on a Dask worker."""
    cmd = [spec.fwcampaign, "--seeds", f"{a}:{b}", *spec.args()]
    env = dict(os.environ)
    proc = subprocess.run(cmd, cwd=REPO, capture_output=True, text=True, env=env)
    if proc.returncode != 0:
        raise CampaignError(f"{' '.join(cmd)}: exit {proc.returncode}: {proc.stderr.strip()}")
    episodes = [json.loads(line) for line in proc.stdout.splitlines() if line.strip()]
    if [e["seed"] for e in episodes] != list(range(a, b)):
        raise CampaignError(f"{' '.join(cmd)}: expected seeds {a}..{b - 1}, got {len(episodes)} lines")
    return episodes


def canonical(episode: dict) -> str:
    """The episode's line for the digest: every field but the CPU time, keys sorted."""
    e = {k: v for k, v in episode.items() if k != "cpu_s"}
    return json.dumps(e, sort_keys=True, separators=(",", ":"))


def digest(episodes: Iterable[dict]) -> str:
    """SHA-256 over the canonical lines in seed order: the same for any chunking and placement."""
    h = hashlib.sha256()
    for e in sorted(episodes, key=lambda e: e["seed"]):
        h.update(canonical(e).encode())
        h.update(b"\n")
    return h.hexdigest()


def chunk_ranges(seeds: Sequence[int], size: int) -> list[tuple[int, int]]:
    s = list(seeds)
    if not s:
        return []
    if s != list(range(s[0], s[0] + len(s))):
        raise CampaignError("seeds must be consecutive")
    lo, hi = s[0], s[0] + len(s)
    return [(a, min(a + size, hi)) for a in range(lo, hi, size)]


def _chunk_path(chunk_dir: Path, a: int, b: int) -> Path:
    return chunk_dir / f"{a:09d}-{b:09d}.jsonl"


def _read_chunk(path: Path, a: int, b: int) -> list[dict] | None:
    """A finished chunk file, or None (missing, partial or corrupt: it is run again)."""
    try:
        episodes = [json.loads(line) for line in path.read_text().splitlines() if line.strip()]
    except (OSError, ValueError):
        return None
    return episodes if [e.get("seed") for e in episodes] == list(range(a, b)) else None


def _write_chunk(path: Path, episodes: list[dict]) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name, suffix=".tmp")
    with os.fdopen(fd, "w") as f:
        for e in episodes:
            f.write(json.dumps(e, separators=(",", ":")) + "\n")
    os.replace(tmp, path)  # atomic: a chunk file is complete or absent


@dataclass
class RunInfo:
    """How a run went (not part of the results' digest)."""

    chunks_total: int = 0
    chunks_reused: int = 0
    workers: int = 0
    scheduler: str = ""
    chunk_dir: str = ""
    wall_s: float = 0.0
    extra: dict = field(default_factory=dict)


def run(seeds: Iterable[int], settings: dict | None = None, scheduler: str | None = None,
        out_dir: str | os.PathLike | None = None, *, overlays: Sequence[str] = (), breaks: Sequence[str] = (),
        chunk_size: int = DEFAULT_CHUNK, n_workers: int | None = None, progress: bool = False,
        fwcampaign: str | os.PathLike | None = None, info: RunInfo | None = None) -> tuple[list[dict], str]:
    """Run the episodes of `seeds` on Dask; returns (episodes in seed order, digest)."""
    import time

    from dask.distributed import Client, LocalCluster, as_completed

    t0 = time.monotonic()
    spec = Spec(settings=tuple((str(k), str(v)) for k, v in (settings or {}).items()),
                overlays=tuple(str(Path(p).resolve()) for p in overlays), breaks=tuple(breaks),
                fwcampaign=str(Path(fwcampaign).resolve()) if fwcampaign else str(FWCAMPAIGN))
    if not Path(spec.fwcampaign).exists():
        raise CampaignError(f"{spec.fwcampaign} not built: run make {Path(spec.fwcampaign).relative_to(REPO)}")
    ranges = chunk_ranges(list(seeds), chunk_size)
    chunk_dir = Path(out_dir) / f"chunks-{spec.key()}" if out_dir is not None else None
    done: dict[tuple[int, int], list[dict]] = {}
    if chunk_dir is not None:
        for a, b in ranges:
            got = _read_chunk(_chunk_path(chunk_dir, a, b), a, b)
            if got is not None:
                done[(a, b)] = got
    todo = [r for r in ranges if r not in done]
    info = info if info is not None else RunInfo()
    info.chunks_total, info.chunks_reused = len(ranges), len(done)
    info.chunk_dir = str(chunk_dir) if chunk_dir else ""
    if todo:
        if scheduler:
            client = Client(scheduler)
            cluster = None
        else:
            workers = n_workers or os.cpu_count() or 1
            cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                   dashboard_address=":0")  # any free port: never clashes
            client = Client(cluster)
        try:
            info.scheduler = scheduler or "LocalCluster"
            info.workers = len(client.scheduler_info().get("workers", {}))
            futures = {client.submit(run_chunk, a, b, spec, key=f"fwcampaign-{spec.key()}-{a}-{b}", pure=False): (a, b)
                       for a, b in todo}
            bar = None
            if progress:
                from tqdm import tqdm
                total = sum(b - a for a, b in ranges)
                bar = tqdm(total=total, initial=sum(b - a for a, b in done), unit="ep", file=sys.stderr,
                           desc="campaign", smoothing=0.05)
            for fut in as_completed(futures):
                a, b = futures[fut]
                episodes = fut.result()
                done[(a, b)] = episodes
                if chunk_dir is not None:
                    _write_chunk(_chunk_path(chunk_dir, a, b), episodes)
                if bar is not None:
                    bar.update(b - a)
            if bar is not None:
                bar.close()
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    episodes = [e for r in ranges for e in done[r]]
    info.wall_s = time.monotonic() - t0
    return episodes, digest(episodes)

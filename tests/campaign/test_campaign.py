"""Tests of the safety campaign (issue 13): the generator's reproducibility, the ground truth's
broad phase against brute force, the oracles against deliberately broken configurations, and
the Dask runner (LocalCluster; a separate `dask scheduler` + `dask worker` on loopback)."""
import json
import os
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
BUILD = Path(os.environ.get("FW_BUILD", "build"))
BUILD = BUILD if BUILD.is_absolute() else ROOT / BUILD
FWCAMPAIGN = BUILD / "bin" / "fwcampaign"
TIGHT = ROOT / "tests" / "campaign" / "tight_radii.ini"
sys.path.insert(0, str(ROOT))

from campaign import runner  # noqa: E402


def fwcampaign(*args, check=True):
    p = subprocess.run([str(FWCAMPAIGN), *map(str, args)], cwd=ROOT, capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"fwcampaign {' '.join(map(str, args))}: exit {p.returncode}: {p.stderr}")
    return p


def episodes(*args):
    return [json.loads(line) for line in fwcampaign(*args).stdout.splitlines()]


def canon(eps):
    return [runner.canonical(e) for e in eps]


def test_generator_reproducible_and_chunk_independent():
    whole = episodes("--seeds", "40:46")
    parts = episodes("--seeds", "43:46") + episodes("--seeds", "40:43")
    assert [e["seed"] for e in whole] == list(range(40, 46))
    assert canon(whole) == canon(sorted(parts, key=lambda e: e["seed"]))
    assert runner.digest(whole) == runner.digest(parts)
    # different seeds draw different episodes (the digest sees it)
    assert runner.digest(episodes("--seeds", "41:47")) != runner.digest(whole)


def test_fields_and_settings():
    (e,) = episodes("--seeds", "7:8", "--set", "r_stop_m=0.3", "--set", "safety.r_release_m=0.33")
    for k in ("scenario", "period_s", "inside", "violations", "first_violations", "completed", "stops",
              "d_true_min_m", "fault", "approaches", "sensor", "settings"):
        assert k in e, k
    assert e["settings"] == {"safety.r_stop_m": "0.3", "safety.r_release_m": "0.33"}
    assert set(e["violations"]) == {f"O{i}" for i in range(1, 8)}
    (p,) = episodes("--seeds", "7:8", "--set", "period_s=0.002")
    assert p["period_s"] == 0.002 and p["ticks"] == 4000


@pytest.mark.parametrize("args,message", [
    (["--seeds", "0:1", "--set", "no_such_key=1"], "not a scenario key"),
    (["--seeds", "0:1", "--set", "r_stop_m=99"], "r_stop_m"),
    (["--seeds", "0:1", "--set", "r_stop_m"], "expected key=value"),
    (["--seeds", "5:2"], "--seeds A:B"),
    (["--seeds", "0:1", "--overlay", "/nonexistent.ini"], "cannot read"),
])
def test_bad_input_is_a_clear_error(args, message):
    p = fwcampaign(*args, check=False)
    assert p.returncode == 2 and message in p.stderr and p.stdout == ""


def test_truth_broad_phase_equals_brute_force():
    p = fwcampaign("--check-truth", 300)
    r = json.loads(p.stdout)
    assert r["mismatches"] == 0 and r["max_abs_diff_m"] == 0.0
    assert r["contacts"] > 0 and r["exact_results"] > 300  # the configurations reach contact and the exact branch


# Each broken configuration, on seeds where the reference runs clean for that oracle, is caught.
# (name, reference arguments, the break, seeds, oracle). The "tight" reference gives the
# firmware the person's physical radii (tests/campaign/tight_radii.ini), so that its distance is
# within the proxy padding of the true one and a release one frame early shows.
NO_HOLD = ["--break", "r_stop_m=0.01", "--break", "sp_enabled=false"]
BROKEN = [
    ("S_p ignored", [], ["--break", "sp_enabled=false"], "0:12", "O2"),
    # a weak brake: the HOLD's path deceleration 0.1 m/s^2 instead of 1.2; O2's rest deadline
    # T_r + T_s0 + v_max / a_stop uses the reference a_stop
    ("weak brake", [], ["--break", "lspb_a_max_mps2=0.1"], "14:15", "O2"),
    ("no HOLD", ["--overlay", TIGHT], NO_HOLD, "0:12", "O2"),
    # contact in motion needs the continuous SSM off too (it slows the arm to a crawl near the
    # person); since the contact band (REQ-SUP-012) a HOLD no longer moves the null space into a
    # person, which is how seed 1 made contact before
    ("no HOLD, contact", ["--overlay", TIGHT], NO_HOLD + ["--break", "ssm=stop_only"], "13:14", "O1"),
    # zero dwell: neither the release dwell nor the stop-go guard's (t_restart_s), which is a
    # dwell too and alone holds seeds 108-111's repeated stops long enough
    ("zero dwell", ["--overlay", TIGHT], ["--break", "t_release_s=0.0001", "--break", "t_restart_s=0"], "108:112", "O3"),
    ("joint caps off", [], ["--break", "campaign.joint_caps=off"], "0:4", "O5"),
    ("robot timeout off", [], ["--break", "campaign.robot_timeout=off"], "31:32", "O6"),
]


@pytest.mark.parametrize("name,reference,brk,seeds,oracle", BROKEN, ids=[b[0] for b in BROKEN])
def test_broken_configuration_is_caught(name, reference, brk, seeds, oracle):
    ref = episodes("--seeds", seeds, *reference)
    assert sum(e["violations"][oracle] for e in ref) == 0, f"{oracle} fires without the break"
    bad = episodes("--seeds", seeds, *reference, *brk)
    caught = [e for e in bad if e["violations"][oracle] > 0]
    assert caught, f"{name}: {oracle} never fired"
    v = [x for x in caught[0]["first_violations"] if x["oracle"] == oracle][0]
    assert v["reason"] and v["tick"] >= 0


def test_a_closest_pair_that_switches_links_is_not_a_speed_up():
    """Seed 337 (S4): in HOLD every robot point slows down, but at tick 139 the closest pair
    moves from link 6 to link 7, whose point approaches the person at 0.116 m/s against link 6's
    0.102: O2 judged on the witness's v_r called that a speed-up; judged on the robot's
    fastest point it is the braking it is."""
    (e,) = episodes("--seeds", "337:338")
    assert e["violations"]["O2"] == 0, e["first_violations"]
    assert e["stops"] >= 1 and e["d_true_min_m"] < 0.2  # the episode still has its close approach


def test_every_stop_is_judged_needed_or_false_and_resume_lag_follows_the_dwell():
    """stop_below_sp has one mark per stop; resume lag (true clearance back above r_release to
    the TCP leaving rest) is positive and grows with T_release (0.05 -> 0.5 s on the same
    episodes), so it measures the dwell and not a constant."""
    import statistics
    short = episodes("--seeds", "0:60", "--set", "t_release_s=0.05")
    long_ = episodes("--seeds", "0:60", "--set", "t_release_s=0.5")
    for e in short + long_:
        assert len(e["stop_below_sp"]) == e["stops"], e["seed"]
    lag_s = [x for e in short for x in e["resume_lag_s"]]
    lag_l = [x for e in long_ for x in e["resume_lag_s"]]
    assert lag_s and lag_l and min(lag_s + lag_l) > 0.0
    assert statistics.median(lag_l) > statistics.median(lag_s) + 0.4
    marks = [b for e in short for b in e["stop_below_sp"]]
    assert any(marks) and not all(marks)  # both kinds occur: the mark is not a constant


def test_runner_digest_independent_of_chunking():
    a, da = runner.run(range(0, 12), chunk_size=5, n_workers=2)
    b, db = runner.run(range(0, 12), chunk_size=4, n_workers=1)
    assert da == db and len(a) == 12 and [e["seed"] for e in b] == list(range(12))


def test_runner_resumes_finished_chunks(tmp_path):
    info = runner.RunInfo()
    _, d1 = runner.run(range(0, 6), out_dir=tmp_path, chunk_size=3, n_workers=1, info=info)
    assert info.chunks_reused == 0
    chunk = sorted((Path(info.chunk_dir)).glob("*.jsonl"))[1]
    chunk.write_text(chunk.read_text().splitlines()[0] + "\n")  # a partial chunk is run again
    info2 = runner.RunInfo()
    _, d2 = runner.run(range(0, 6), out_dir=tmp_path, chunk_size=3, n_workers=1, info=info2)
    assert info2.chunks_reused == 1 and d1 == d2
    # other settings: other chunk files (nothing reused)
    info3 = runner.RunInfo()
    runner.run(range(0, 3), {"safety.r_stop_m": "0.2"}, out_dir=tmp_path, chunk_size=3, n_workers=1, info=info3)
    assert info3.chunks_reused == 0 and info3.chunk_dir != info.chunk_dir


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_dask_scheduler_and_worker_processes_give_the_local_digest(tmp_path):
    """`dask scheduler` and `dask worker` as separate processes on loopback, 300 episodes
    through --scheduler: the same digest as the LocalCluster."""
    py = sys.executable
    port = _free_port()
    addr = f"tcp://127.0.0.1:{port}"
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    sched = subprocess.Popen([py, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1", "--port", str(port),
                              "--dashboard-address", ":0", "--no-show"], cwd=tmp_path, env=env,
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    worker = None
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            with socket.socket() as s:
                if s.connect_ex(("127.0.0.1", port)) == 0:
                    break
            time.sleep(0.2)
        worker = subprocess.Popen([py, "-m", "distributed.cli.dask_worker", addr, "--nworkers", "2", "--nthreads", "1",
                                   "--no-dashboard", "--local-directory", str(tmp_path / "w")], cwd=tmp_path, env=env,
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        short = {"scenario.duration_s": "2"}  # 2 s episodes: the same code paths at a quarter of the cost
        remote, dr = runner.run(range(0, 300), short, scheduler=addr, chunk_size=50)
        local, dl = runner.run(range(0, 300), short, chunk_size=75, n_workers=2)
        assert len(remote) == 300 and dr == dl
    finally:
        for p in (worker, sched):
            if p is not None:
                p.terminate()
                try:
                    p.wait(timeout=20)
                except subprocess.TimeoutExpired:
                    p.kill()


def test_fwsim_campaign_seed_reproduces_an_episode(tmp_path):
    fwsim = BUILD / "bin" / "fwsim"
    csv = tmp_path / "ep.csv"
    p = subprocess.run([str(fwsim), "--campaign-seed", "3", "--telemetry-csv", str(csv), "--summary-json", "-", "--quiet"],
                       cwd=ROOT, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    summary = json.loads(p.stdout)
    (e,) = episodes("--seeds", "3:4")
    assert summary["scenario"] == e["scenario"] and summary["period_s"] == e["period_s"]
    assert summary["ticks"] == e["ticks"] == len(csv.read_text().splitlines()) - 1
    bad = subprocess.run([str(fwsim), "--campaign-seed", "3", "--scenario", "data/scenarios/s4.ini"], cwd=ROOT,
                         capture_output=True, text=True)
    assert bad.returncode == 2 and "--campaign-seed" in bad.stderr

"""make calibrate (issue 14): the sweep on the campaign engine, the feasible set, the choice,
the outputs and the overlay they recommend.

The deliberately infeasible point. T_release = 0 itself is refused by the firmware's
configuration check (a dwell is at least one tick, safety_sup_cfg.c), so as a setting it never
runs and is infeasible by refusal (test_zero_dwell_setting...). Lowering the dwell as a setting
to one tick is NOT flagged by the oracles: O3 then judges against that same one-tick dwell
(measured on seeds 100000..100499: no O3, O4 only after sensor faults, 36 episodes vs the
thesis' 37). The dwell that matters is the cell's requirement: the point `dwell0` runs the
firmware with a one-tick dwell while the cell asks for the scenario's 0.05 s (fwcampaign
--break, as the campaign's own zero-dwell test; the stop-go guard t_restart_s, a dwell as well, is
broken to 0 with it), on seeds 102..110 with the firmware's human
capsules at the person's physical radii (tests/campaign/tight_radii.ini): seed 110 (S3) has a
release the dwell decides, and O3 flags it; seed 102 completes its task (with the stop-go guard
seed 110 no longer does), so the points have a time to complete to be compared on.
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from campaign.calibrate import __main__ as cal
from campaign.calibrate import output, select

REPO = Path(__file__).resolve().parents[2]
BUILD = Path(os.environ.get("FW_BUILD", REPO / "build"))
TIGHT = str(REPO / "tests" / "campaign" / "tight_radii.ini")
POINTS = [
    {"name": "thesis", "settings": {}},
    {"name": "dwell_long", "settings": {"t_release_s": "0.1"}},
    {"name": "dwell0", "settings": {}, "breaks": ["t_release_s=0.0001", "t_restart_s=0"]},
]


@pytest.fixture(scope="module")
def sweep(tmp_path_factory):
    """The 3-point sweep through the command line, once: (results.json, its directory)."""
    d = tmp_path_factory.mktemp("cal")
    pts = d / "points.json"
    pts.write_text(json.dumps(POINTS))
    rc = cal.main(["--points-json", str(pts), "--n", "9", "--seed-base", "102", "--overlay", TIGHT, "--workers", "2",
                   "--chunk", "2", "--out", str(d / "out"), "--work", str(d / "work")])
    return rc, json.loads((d / "out" / "results.json").read_text()), d / "out"


def test_a_3_point_sweep_marks_the_zero_dwell_point_infeasible_and_never_recommends_it(sweep):
    rc, res, _ = sweep
    by = {p["name"]: p for p in res["points"]}
    bad = by["dwell0"]
    assert bad["metrics"]["violations"]["inside"]["O3"] > 0, "the oracles did not flag the one-tick dwell"
    assert not bad["feasible"]
    sel = res["selection"]
    assert "dwell0" not in sel["feasible"] and "dwell0" not in sel["pareto"] and sel["recommended"] != "dwell0"
    assert sel["why"]["dwell0"].startswith("infeasible")
    # the subset holds approaches, and the reference runs clean on it
    assert by["thesis"]["feasible"] and by["thesis"]["metrics"]["violations_judged"] == 0
    assert rc == 0 and sel["recommended"] in ("thesis", "dwell_long")
    # every point was judged on the same episodes: the same seeds, digests of their own
    assert len({p["digest"] for p in res["points"]}) == 3 and res["meta"]["seeds"] == [102, 111]


def test_zero_dwell_setting_is_refused_by_the_firmware_and_infeasible(tmp_path):
    pts = [{"name": "thesis", "settings": {}}, {"name": "zero", "settings": {"t_release_s": "0"}}]
    res = cal.evaluate(pts, range(102, 103), overlays=[TIGHT], workers=1, chunk=1, work=str(tmp_path),
                       log=lambda *_: None)  # seed 102 completes its task (3.94 s): a time to complete
    by = {p["name"]: p for p in res["points"]}
    assert by["zero"]["refused"] and "invalid scenario" in by["zero"]["refused"]
    assert not by["zero"]["feasible"] and res["selection"]["recommended"] == "thesis"
    assert "refused" in res["selection"]["why"]["zero"]


def _m(t, stops=0.5, false=0.1, d=0.1, viol=0, rate=0.5):
    return {"errors": 0, "episodes": 10, "violations_judged": viol, "completion_rate": rate, "t_complete_median_s": t,
            "stops_per_approach": stops, "false_stops_per_approach": false, "d_true_min_p5_m": d}


def test_the_choice_is_the_fastest_pareto_point_and_never_an_infeasible_one():
    pts = [{"name": "thesis", "metrics": _m(5.0)},
           {"name": "fast_unsafe", "metrics": _m(3.0, viol=1)},          # fastest, but a violation
           {"name": "fast", "metrics": _m(4.0, stops=0.6)},
           {"name": "dominated", "metrics": _m(4.5, stops=0.7, d=0.05)},  # slower, more stops, less room than fast
           {"name": "slow_completion", "metrics": _m(3.5, rate=0.3)},     # completes less than the thesis
           {"name": "overhead", "metrics": _m(3.8), "overhead": {"overhead_mean_rel": 0.5}}]
    sel = select.choose(pts)
    assert sel["recommended"] == "fast"
    assert "fast_unsafe" not in sel["feasible"] and "dominated" not in sel["pareto"]
    assert "completion" in sel["why"]["slow_completion"] and "overhead" in sel["why"]["overhead"]
    assert select.choose([{"name": "thesis", "metrics": _m(5.0, viol=2)}])["recommended"] is None


def test_the_outputs_hold_the_thesis_row_beside_the_recommendation_and_the_plots(sweep):
    _, res, out = sweep
    md = (out / "results.md").read_text()
    rec = res["selection"]["recommended"]
    beside = md.split("## The thesis' settings beside the recommendation")[1].split("##")[0]
    assert "| thesis |" in beside and f"| {rec} |" in beside and "t median" in beside and "d_min" in beside
    for f in ("pareto.png", "effect_time.png", "effect_clearance.png", "effect_stops.png", "recommended.ini"):
        assert (out / f).stat().st_size > 0, f
    ini = (out / "recommended.ini").read_text()
    assert next(p for p in res["points"] if p["name"] == rec)["digest"] in ini  # the evidence: its digest


def test_a_recommended_overlay_applies_through_fwsim_and_fwcampaign(tmp_path):
    point = {"name": "p", "settings": {"r_stop_m": "0.21", "r_release_m": "0.26", "period_s": "0.002"}}
    ov = tmp_path / "rec.ini"
    ov.write_text(output.overlay_text(point, ["evidence line"]))
    flat = subprocess.run([str(BUILD / "bin" / "fwsim"), "--scenario", "data/scenarios/s4.ini", "--overlay", str(ov),
                           "--print-scenario"], cwd=REPO, capture_output=True, text=True, check=True).stdout
    assert "r_stop_m = 0.21\n" in flat and "r_release_m = 0.26\n" in flat and "period_s = 0.002\n" in flat
    line = subprocess.run([str(BUILD / "bin" / "fwcampaign"), "--seeds", "0:1", "--overlay", str(ov)], cwd=REPO,
                          capture_output=True, text=True, check=True).stdout
    e = json.loads(line)
    assert e["period_s"] == 0.002 and e["settings"]["safety.r_stop_m"] == "0.21"


def test_help_and_bad_input():
    p = subprocess.run([sys.executable, "-m", "campaign.calibrate", "--help"], cwd=REPO, capture_output=True, text=True,
                       env={**os.environ, "PYTHONPATH": str(REPO)})
    assert p.returncode == 0 and "--points" in p.stdout and "recommended.ini" in p.stdout
    p = subprocess.run([sys.executable, "-m", "campaign.calibrate", "--overlay", "/nonexistent.ini"], cwd=REPO,
                       capture_output=True, text=True, env={**os.environ, "PYTHONPATH": str(REPO)})
    assert p.returncode == 2 and "no such file" in p.stderr


def test_make_run_takes_an_overlay_and_replay_reproduces_the_run_without_it(tmp_path):
    """scripts/run_scenario.sh (make run) with OVERLAY: fw_host --overlay, the run's scenario.ini
    is the scenario as run, and replay re-runs the record bit-exactly from its manifest alone."""
    ov = tmp_path / "cell.ini"
    ov.write_text("# a cell's radii\n[safety]\nr_stop_m = 0.22\nr_release_m = 0.26\n")
    env = {**os.environ, "OVERLAY": str(ov), "RUN_VIZ": "0", "RUN_DURATION": "1"}
    p = subprocess.run(["scripts/run_scenario.sh", "s4", str(BUILD)], cwd=REPO, capture_output=True, text=True, env=env)
    assert p.returncode == 0, p.stderr[-2000:]
    run = next(line.split("run: ", 1)[1].strip() for line in p.stdout.splitlines() + p.stderr.splitlines()
               if line.startswith("run: runs/"))
    d = REPO / run
    try:
        sc = (d / "scenario.ini").read_text()
        assert "r_stop_m = 0.22\n" in sc and "r_release_m = 0.26\n" in sc
        assert "r_stop_m = 0.25" in (d / "scenario-base.ini").read_text() and (d / "overlay-1.ini").exists()
        r = subprocess.run([str(BUILD / "bin" / "replay"), str(d)], cwd=REPO, capture_output=True, text=True)
        assert r.returncode == 0 and "identical:" in r.stdout + r.stderr, r.stdout + r.stderr
    finally:
        subprocess.run(["rm", "-rf", str(d)], check=False)
    bad = tmp_path / "bad.ini"
    bad.write_text("[safety]\nr_stpo_m = 0.2\n")
    p = subprocess.run(["scripts/run_scenario.sh", "s4", str(BUILD)], cwd=REPO, capture_output=True, text=True,
                       env={**env, "OVERLAY": str(bad)})
    assert p.returncode == 2 and "bad.ini:2: unknown key" in p.stderr

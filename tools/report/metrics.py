"""The run's summary numbers (thesis Tables 6.3, 6.5, 6.7, 6.8, 6.10-6.13) from a loaded Run.

Completion rule (the telemetry has no completed flag): an LSPB run (s finite) is complete when
s reached 1 (s >= 1 - 1e-9) and the last mode is TRACK or CAUTION; time to complete = the first
t with s >= 1 - 1e-9. A vector-field run (s NaN) is complete when the TCP is within the accept
radius of the goal (scenario goal_W_m, else the last reference) at the end and the last mode is
TRACK or CAUTION; time to complete = the first t from which the TCP stays inside. A fixed-TCP run
(S5) has no goal: completed = n/a.
Stops: entries into HOLD (mode HOLD on a tick whose previous tick was not HOLD; a run that starts in
HOLD does not count that as a stop); releases: HOLD -> RECOVERY transitions. d_min_true: min of SIM_TRUTH min_distance while the person is present.
Approaches (as fwsim counts them, firmware/sim/sim_metrics.c): the conditioned distance d_min falls
below r_caution, and the approach ends when it is back above r_caution + h_caution; stops per
approach are the stops inside each. Time at reduced speed: ticks with the SSM time scale k < 1.
"""

import math

import numpy as np

import panda_facts
from panda_facts import SCENARIO_DEFAULTS

from .load import MODE_CAUTION, MODE_HOLD, MODE_RECOVERY, MODE_TRACK, scenario_value

SAT_BITS = (("uniform", 1), ("clip", 2), ("step", 4), ("position", 8), ("task_cap", 16), ("rate", 32),
            ("leak", 64))
# Franka's joint limits (firmware/kin/panda_model.c), for the joint-range binding count.
Q_MIN, Q_MAX = np.asarray(panda_facts.Q_MIN), np.asarray(panda_facts.Q_MAX)
BIND_REL = 1e-6   # a limiter binds when |value| >= (1 - BIND_REL) * cap
JOINT_BAND = 1e-3  # [rad] "at the joint limit" band


def _nanstat(f, x):
    x = np.asarray(x, dtype=float)
    x = x[np.isfinite(x)]
    return float(f(x)) if x.size else math.nan


def config(sc, run):
    law = sc.get("primary_task.type", "")
    lspb = bool(np.isfinite(run.tel["s"]).any())
    # what the scenario file leaves out is the firmware's default for that scenario (S4's, the
    # make run scenario, without a file): panda_facts is generated from fw_ctrl_cfg_default
    d = SCENARIO_DEFAULTS.get(int(scenario_value(sc, "id", 4)), SCENARIO_DEFAULTS[4])
    v_key = "lspb_v_max_mps" if lspb else "vf_v_max_mps"
    return {
        "law": law or ("lspb" if lspb else "vfield"),
        "r_stop": scenario_value(sc, "r_stop_m", d["r_stop_m"]),
        "r_release": scenario_value(sc, "r_release_m", d["r_release_m"]),
        "accept": scenario_value(sc, "accept_radius_m",
                                 scenario_value(sc, "vf_r_accept_m", d["accept_radius_m" if lspb else "vf_r_accept_m"])),
        "joint_cap": scenario_value(sc, "joint_cap_radps", d["joint_cap_radps"]),
        "step_cap": math.radians(scenario_value(sc, "step_cap_deg", d["step_cap_deg"])),
        "v_cap": scenario_value(sc, v_key, d[v_key]),
        "r_caution": scenario_value(sc, "r_caution_m", d["r_caution_m"]),
        "h_caution": scenario_value(sc, "h_caution_m", d["h_caution_m"]),
        "goal": scenario_value(sc, "goal_W_m", None, 3),
    }


def transitions(mode, into, frm=None):
    """Tick indices where mode becomes `into` (from `frm` if given)."""
    prev = np.concatenate((mode[:1], mode[:-1]))  # the first tick is no transition
    hit = (mode == into) & (prev != into)
    if frm is not None:
        hit &= prev == frm
    return np.nonzero(hit)[0]


def completion(run, cfg):
    t, tel = run.tel["t"], run.tel
    last_ok = int(tel["mode"][-1]) in (MODE_TRACK, MODE_CAUTION)
    if cfg["law"] == "fixed_tcp":
        return None, math.nan
    s = tel["s"]
    if np.isfinite(s).any():
        done = np.nonzero(s >= 1.0 - 1e-9)[0]
        t_done = float(t[done[0]]) if done.size else math.nan
        return bool(done.size and last_ok), t_done
    goal = cfg["goal"] if cfg["goal"] is not None else tel["p_W_ref"][-1]
    dist = np.linalg.norm(tel["p_W_tcp"] - goal, axis=1)
    inside = dist <= cfg["accept"]
    if not inside[-1]:
        return False, math.nan
    out = np.nonzero(~inside)[0]
    k = out[-1] + 1 if out.size else 0
    return bool(last_ok), float(t[k])


def approaches(run, cfg, stops):
    """[(i_start, i_end)] tick ranges of the approaches, and the stops in each."""
    d = np.nan_to_num(run.tel["d_min"], nan=np.inf)
    out, start = [], None
    for i, x in enumerate(d):
        if start is None and x < cfg["r_caution"]:
            start = i
        elif start is not None and x > cfg["r_caution"] + cfg["h_caution"]:
            out.append((start, i))
            start = None
    if start is not None:
        out.append((start, len(d)))
    per = [int(((stops >= a) & (stops < b)).sum()) for a, b in out]
    return out, per


def summarize(run, cfg):
    tel, t = run.tel, run.tel["t"]
    n = len(t)
    dt = float(np.median(tel["period"])) if n else math.nan
    mode = tel["mode"].astype(int)
    stops = transitions(mode, MODE_HOLD)
    releases = transitions(mode, MODE_RECOVERY, MODE_HOLD)
    completed, t_done = completion(run, cfg)
    p = tel["p_W_tcp"]
    step = np.linalg.norm(np.diff(p, axis=0), axis=1) if n > 1 else np.zeros(0)
    v_tcp = step / dt if n > 1 else np.zeros(0)
    drift = np.linalg.norm(p - p[0], axis=1) * 1e3
    dq_deg = np.degrees(tel["q"] - tel["q"][0])
    flags = tel["saturation_flags"].astype(int)
    dqc = np.abs(tel["dq_cmd"])
    binds = {
        "speed": (dqc >= (1 - BIND_REL) * cfg["joint_cap"]).sum(axis=0),
        "step": (dqc * dt >= (1 - BIND_REL) * cfg["step_cap"]).sum(axis=0),
        "joint": ((tel["q_cmd"] <= Q_MIN + JOINT_BAND) | (tel["q_cmd"] >= Q_MAX - JOINT_BAND)).sum(axis=0),
    }
    leak_active = tel["leak_pre"] > 0
    ratio = (_nanstat(np.median, tel["leak_pre"][leak_active]) / _nanstat(np.median, tel["leak_post"][leak_active])
             if leak_active.any() else math.nan)
    spans, per_approach = approaches(run, cfg, stops)
    k = tel["ssm_k"]
    reduced = np.isfinite(k) & (k < 1.0 - 1e-12)
    return {
        "approaches": len(spans), "stops_per_approach": per_approach,
        "time_reduced_speed_s": float(reduced.sum() * dt), "ssm_k_min": _nanstat(np.min, k),
        "ticks": n, "period_s": dt, "t_end_s": float(t[-1]) if n else math.nan,
        "completed": completed, "t_complete_s": t_done,
        "stops": int(stops.size), "stop_times_s": [float(t[k]) for k in stops],
        "releases": int(releases.size), "release_times_s": [float(t[k]) for k in releases],
        "time_in_hold_s": float((mode == MODE_HOLD).sum() * dt),
        "d_min_fw_m": _nanstat(np.min, tel["d_min"]), "d_raw_min_m": _nanstat(np.min, tel["d_raw"]),
        "d_min_true_m": _nanstat(np.min, run.truth_d),
        "kappa_max": _nanstat(np.max, tel["kappa"]), "kappa_median": _nanstat(np.median, tel["kappa"]),
        "sigma_min_min": _nanstat(np.min, tel["sigma_min"]),
        "cap_fraction": {name: float(((flags & bit) != 0).mean()) if n else math.nan for name, bit in SAT_BITS},
        "leak_pre_median": _nanstat(np.median, tel["leak_pre"]), "leak_pre_p95": _nanstat(lambda x: np.percentile(x, 95), tel["leak_pre"]),
        "leak_post_median": _nanstat(np.median, tel["leak_post"]), "leak_post_p95": _nanstat(lambda x: np.percentile(x, 95), tel["leak_post"]),
        "leak_post_max": _nanstat(np.max, tel["leak_post"]), "leak_reduction": ratio,
        "v_tcp_avg_mps": _nanstat(np.mean, v_tcp), "v_tcp_peak_mps": _nanstat(np.max, v_tcp),
        "path_length_m": float(step.sum()),
        "tcp_drift_rms_mm": float(np.sqrt(np.mean(drift ** 2))) if n else math.nan,
        "tcp_drift_max_mm": float(drift.max()) if n else math.nan,
        "joint_rms_deg": np.sqrt(np.mean(dq_deg ** 2, axis=0)).tolist(),
        "joint_peak_deg": np.abs(dq_deg).max(axis=0).tolist(),
        "binds": {k: v.astype(int).tolist() for k, v in binds.items()},
        "dq_cmd_peak_radps": float(np.linalg.norm(tel["dq_cmd"], axis=1).max()) if n else math.nan,
        "final_goal_distance_m": (float(np.linalg.norm(p[-1] - cfg["goal"])) if cfg["goal"] is not None else math.nan),
        "overruns": int(tel["overrun_count"][-1]) if n else 0,
    }

"""Read a run log (FW_TELEMETRY, SIM_TRUTH) into numpy arrays, and a scenario INI into a dict."""

import math

import numpy as np
from panda_facts import MODE_CAUTION, MODE_HOLD, MODE_RECOVERY, MODE_TRACK, MODES  # noqa: F401 (re-exported)

# Telemetry fields kept (scalars); vectors are handled by VECTORS.
SCALARS = ("utime", "tick", "t", "period", "scenario", "mode", "task_enabled", "speed_scale", "posture_gain",
           "human_ok", "completed", "d_raw", "d_min", "s_p", "r_stop_eff", "v_r", "ssm_k", "v_allow", "ssm_bind", "s", "sdot", "e_pos", "sigma_min", "kappa",
           "manipulability", "joint_margin", "damping_lambda", "gamma", "leak_pre", "leak_post", "rank",
           "saturation_flags", "monitor_flags", "compute_cycles", "budget_cycles", "overrun_count", "status")
VECTORS = ("p_W_tcp", "p_W_ref", "q", "dq", "dq_cmd", "q_cmd", "twist_B_cmd")


class Run:
    """tel[name] -> (N,) or (N, k) arrays, one row per FW_TELEMETRY; truth_t [s] / truth_d [m]
    (SIM_TRUTH min_distance where the person is present); counts per channel."""

    def __init__(self):
        self.tel = {}
        self.truth_utime = np.zeros(0, dtype=np.int64)
        self.truth_d = np.zeros(0)
        self.counts = {}

    def __len__(self):
        return len(self.tel.get("t", ()))


def _open(path):
    import lcm
    try:
        return lcm.EventLog(path, "r")
    except (IOError, OSError) as e:
        raise OSError(f"{path}: cannot open LCM log ({e})")


def read_run(path, truth_path=None):
    """Telemetry from `path` (the firmware's record, or a bus log), SIM_TRUTH from `truth_path`
    (the bus log; default: the same file). The two are aligned by utime (simulation time)."""
    from hrc import lcmt_fw_telemetry, lcmt_sim_truth

    rows = {k: [] for k in SCALARS + VECTORS}
    tu, td = [], []
    run = Run()
    fp_tel = lcmt_fw_telemetry._get_packed_fingerprint()
    fp_truth = lcmt_sim_truth._get_packed_fingerprint()
    paths = [path] if truth_path in (None, path) else [path, truth_path]
    for i, p in enumerate(paths):
        want_tel = i == 0
        want_truth = (len(paths) == 1) or i == 1
        log = _open(p)
        n = 0
        try:
            for ev in log:
                n += 1
                if i == 0:
                    run.counts[ev.channel] = run.counts.get(ev.channel, 0) + 1
                if want_tel and ev.channel == "FW_TELEMETRY" and ev.data[:8] == fp_tel:
                    m = lcmt_fw_telemetry.decode(ev.data)
                    for k in SCALARS:
                        rows[k].append(getattr(m, k))
                    for k in VECTORS:
                        rows[k].append(list(getattr(m, k)))
                elif want_truth and ev.channel == "SIM_TRUTH" and ev.data[:8] == fp_truth:
                    m = lcmt_sim_truth.decode(ev.data)
                    tu.append(m.utime)
                    td.append(m.min_distance if (m.human_present and m.min_distance < 0.5 * m.DIST_NONE) else math.nan)
        except (IOError, OSError, ValueError) as e:
            raise ValueError(f"{p}: unreadable log after {n} events ({e})")
        finally:
            log.close()
    if not rows["t"]:
        raise ValueError(f"{path}: no FW_TELEMETRY messages")
    for k in SCALARS:
        dtype = np.float64 if k not in ("utime", "tick", "compute_cycles", "budget_cycles") else np.int64
        run.tel[k] = np.asarray(rows[k], dtype=dtype)
    for k in VECTORS:
        run.tel[k] = np.asarray(rows[k], dtype=np.float64)
    order = np.argsort(np.asarray(tu, dtype=np.int64), kind="stable")
    run.truth_utime = np.asarray(tu, dtype=np.int64)[order]
    run.truth_d = np.asarray(td, dtype=np.float64)[order]
    return run


def read_scenario(path):
    """{'section.key': 'value'} of a scenario INI (comments after '#'); '' for no file."""
    out = {}
    if not path:
        return out
    section = ""
    with open(path, encoding="utf-8") as f:
        for n, line in enumerate(f, 1):
            line = line.split("#", 1)[0].strip()
            if not line:
                continue
            if line.startswith("[") and line.endswith("]"):
                section = line[1:-1].strip()
            elif "=" in line:
                k, v = line.split("=", 1)
                out[f"{section}.{k.strip()}" if section else k.strip()] = v.strip()
            else:
                raise ValueError(f"{path}:{n}: expected 'key = value' or '[section]'")
    return out


def scenario_value(sc, key, default, n=1):
    """A number (n=1) or n numbers from the scenario, by key in any section."""
    for k, v in sc.items():
        if k.split(".")[-1] == key:
            try:
                vals = [float(x) for x in v.split(",")]
            except ValueError:
                raise ValueError(f"scenario: {k} = {v}: not a number")
            if len(vals) != n:
                raise ValueError(f"scenario: {k} needs {n} numbers")
            return vals[0] if n == 1 else np.asarray(vals)
    return default

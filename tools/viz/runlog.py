"""A run's record as the scene needs it, sampled for an animation.

From the firmware's flight record (fw.lcmlog): RUN_MANIFEST (the scenario text), every
FW_TELEMETRY (q, mode, witness points, r_stop_eff, TCP), every HUMAN_SKELETON with its
FW_INPUT_VERDICT (only accepted frames reach the firmware's human model). From the bus log
(run.lcmlog, optional): SIM_TRUTH (the simulated person's true capsules). Time axis: controller
time t [s] of FW_TELEMETRY; the other streams are matched by utime [us] (simulation time).
"""

import configparser
import json
import math
import os
import struct

import numpy as np

from .fwgeom import ROOT

MODES = ("INIT", "TRACK", "CAUTION", "HOLD", "RECOVERY", "FAULT")
TEL_VECTORS = ("q", "p_W_tcp", "p_W_witness_robot", "p_W_witness_human")
TEL_SCALARS = ("utime", "t", "mode", "mode_prev", "d_raw", "d_min", "r_stop_eff", "human_ok",
               "witness_robot_link", "witness_human_capsule", "skeleton_seq")
INT_SCALARS = ("utime", "skeleton_seq")


def _utime_of(data):
    """utime [us]: every type here starts with int64 utime, right after the 8-byte fingerprint."""
    return struct.unpack(">q", data[8:16])[0]


def scenario_from_text(text):
    """{'section.key': 'value'} from INI text (comments after '#'), as tools/report reads a file."""
    c = configparser.ConfigParser(inline_comment_prefixes=("#",), interpolation=None)
    c.optionxform = str  # keys keep their case (base_W_m)
    c.read_string(text)
    return {f"{s}.{k}": v.split("#", 1)[0].strip() for s in c.sections() for k, v in c.items(s)}


def _floats(sc, key, n, default):
    v = sc.get(key)
    if v is None:
        return list(default)
    vals = [float(x) for x in v.split(",")]
    if len(vals) != n:
        raise ValueError(f"scenario: {key} needs {n} numbers")
    return vals


def cell_model():
    """data/cell.json (the table, the default base pose)."""
    with open(os.path.join(ROOT, "data", "cell.json"), encoding="utf-8") as f:
        return json.load(f)


def geometry_params(sc):
    """The fwcli capsules parameters of a scenario: T_W_B (scene.base_W_m, default data/cell.json),
    T_W_S (human.sensor_yaw_deg about z_W, human.sensor_p_W_m; scenario.c: default identity) and
    the [safety] human model overrides (the rest keeps the firmware's defaults)."""
    cell = cell_model()
    p_b = _floats(sc, "scene.base_W_m", 3, cell["T_W_B"]["p"])
    T_W_B = np.eye(4)
    T_W_B[:3, 3] = p_b
    yaw = math.radians(float(sc.get("human.sensor_yaw_deg", "0")))
    T_W_S = np.eye(4)
    T_W_S[:2, :2] = [[math.cos(yaw), -math.sin(yaw)], [math.sin(yaw), math.cos(yaw)]]
    T_W_S[:3, 3] = _floats(sc, "human.sensor_p_W_m", 3, (0.0, 0.0, 0.0))
    human = {}
    for k in ("r_upper_arm", "r_forearm", "r_torso", "r_head"):
        if f"safety.{k}_m" in sc:
            human[k] = float(sc[f"safety.{k}_m"])
    for k in ("hand_spheres", "keepout"):
        if f"safety.{k}" in sc:
            v = sc[f"safety.{k}"]
            if v not in ("true", "false"):
                raise ValueError(f"scenario: safety.{k} must be true or false")
            human[k] = v == "true"
    return {"T_W_B": T_W_B.tolist(), "T_W_S": T_W_S.tolist(), "human": human}


class Record:
    """tel[name]: (N,) or (N, k) arrays per FW_TELEMETRY; skel_utime (M,) [us], skel_seq (M,) and
    skel_p (M, 11, 3) [m] of the skeleton frames fw_host accepted (verdict time, frame seq);
    truth: {utime: SIM_TRUTH message} (lazy)."""

    def __init__(self):
        self.tel = {}
        self.skel_utime = np.zeros(0, dtype=np.int64)
        self.skel_seq = {}
        self.skel_p = np.zeros((0, 11, 3))
        self.scenario = {}
        self.run_id = ""
        self._truth_raw = {}

    def __len__(self):
        return len(self.tel.get("t", ()))

    def truth_at(self, utime):
        """The SIM_TRUTH of that utime (decoded), or None."""
        raw = self._truth_raw.get(int(utime))
        if raw is None:
            return None
        from hrc import lcmt_sim_truth
        return lcmt_sim_truth.decode(raw)


def read(fw_log, bus_log=None, scenario_path=None):
    import lcm
    from hrc import lcmt_fw_telemetry, lcmt_human_skeleton, lcmt_input_verdict, lcmt_run_manifest, lcmt_sim_truth

    rec = Record()
    rows = {k: [] for k in TEL_SCALARS + TEL_VECTORS}
    su, sp = [], []
    pending = None  # the last HUMAN_SKELETON, waiting for its verdict
    fp_tel = lcmt_fw_telemetry._get_packed_fingerprint()
    manifest_text = None
    log = lcm.EventLog(fw_log, "r")
    try:
        for ev in log:
            ch = ev.channel
            if ch == "FW_TELEMETRY" and ev.data[:8] == fp_tel:
                m = lcmt_fw_telemetry.decode(ev.data)
                for k in TEL_SCALARS:
                    rows[k].append(getattr(m, k))
                for k in TEL_VECTORS:
                    rows[k].append(list(getattr(m, k)))
            elif ch == "HUMAN_SKELETON":
                pending = ev.data
            elif ch == "FW_INPUT_VERDICT":
                v = lcmt_input_verdict.decode(ev.data)
                if v.kind == v.KIND_SKELETON and pending is not None and v.accepted:
                    s = lcmt_human_skeleton.decode(pending)
                    su.append(v.utime)
                    sp.append(s.p_W)
                    rec.skel_seq.setdefault(s.seq, len(sp) - 1)
                pending = None
            elif ch == "RUN_MANIFEST" and manifest_text is None:
                m = lcmt_run_manifest.decode(ev.data)
                manifest_text = m.scenario_text
                rec.run_id = m.run_id
    finally:
        log.close()
    if not rows["t"]:
        raise ValueError(f"{fw_log}: no FW_TELEMETRY messages")
    for k in TEL_SCALARS:
        rec.tel[k] = np.asarray(rows[k], dtype=np.int64 if k in INT_SCALARS else np.float64)
    for k in TEL_VECTORS:
        rec.tel[k] = np.asarray(rows[k], dtype=np.float64)
    rec.skel_utime = np.asarray(su, dtype=np.int64)
    rec.skel_p = np.asarray(sp, dtype=np.float64).reshape(-1, 11, 3)
    if scenario_path:
        with open(scenario_path, encoding="utf-8") as f:
            rec.scenario = scenario_from_text(f.read())
    elif manifest_text:
        rec.scenario = scenario_from_text(manifest_text)
    if bus_log and os.path.exists(bus_log):
        fp_truth = lcmt_sim_truth._get_packed_fingerprint()
        log = lcm.EventLog(bus_log, "r")
        try:
            for ev in log:
                if ev.channel == "SIM_TRUTH" and ev.data[:8] == fp_truth:
                    rec._truth_raw[_utime_of(ev.data)] = ev.data
        finally:
            log.close()
    return rec


def sample_rows(rec, fps):
    """Telemetry row indices for an animation at `fps`: the first row at or after each 1/fps step,
    every row where the supervisor mode changed, and the last row (sorted, unique)."""
    t = rec.tel["t"]
    grid = np.arange(t[0], t[-1], 1.0 / fps)
    idx = set(np.searchsorted(t, grid).tolist())
    mode = rec.tel["mode"]
    idx.update(np.nonzero(mode[1:] != mode[:-1])[0] + 1)
    idx.add(len(t) - 1)
    return sorted(i for i in idx if 0 <= i < len(t))


def skeleton_at(rec, row):
    """The skeleton (11, 3) of telemetry row `row`: the frame fw_host last accepted and handed to the
    safety layer, as the row's skeleton_seq names it, or None (-1: no frame yet). (The safety layer
    may still refuse it, e.g. a bone jump: the mode, FAULT, then says so.)"""
    k = rec.skel_seq.get(int(rec.tel["skeleton_seq"][row]))
    return None if k is None else rec.skel_p[k]


def first_hold_time(rec):
    """Controller time [s] of the first stop: the first tick in HOLD whose previous tick was not
    (the report's rule, tools/report/metrics.py: a run that starts in HOLD has not stopped), or None."""
    mode = rec.tel["mode"]
    hold = MODES.index("HOLD")
    hits = np.nonzero((mode[1:] == hold) & (mode[:-1] != hold))[0] + 1
    return None if hits.size == 0 else float(rec.tel["t"][hits[0]])

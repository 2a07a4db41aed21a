"""The scene's state at each animation sample: one fwcli capsules request per sample gives the
link frames, the posed robot proxies and the firmware's human capsules; the telemetry gives the
mode, the witness segment and the effective stop radius; SIM_TRUTH the simulated person."""

import math

import numpy as np

from . import runlog


def _finite(v):
    return v is not None and all(math.isfinite(x) for x in np.ravel(v))


def build(rec, geom, fps):
    """[frame dict], one per sampled telemetry row (runlog.sample_rows), and the fwcli tables.
    A frame: t [s], utime [us], mode (name), links_W (9 x 4x4), robot [{link, group, a, b, r}],
    human [{name, a, b, r, active}] or None (no accepted skeleton yet), witness (p_robot, p_human)
    or None, r_stop_eff [m] or None, tcp [3], truth [(a, b, r) per SIM_TRUTH part] or None."""
    gp = runlog.geometry_params(rec.scenario)
    rows = runlog.sample_rows(rec, fps)
    tel = rec.tel
    reqs, skel = [], []
    for i in rows:
        req = {"q": tel["q"][i].tolist(), "T_W_B": gp["T_W_B"], "T_W_S": gp["T_W_S"]}
        if gp["human"]:
            req["human"] = gp["human"]
        s = runlog.skeleton_at(rec, i)
        if s is not None and _finite(s):
            req["skeleton"] = s.tolist()
        reqs.append(req)
        skel.append("skeleton" in req)
    answers = geom.query(reqs)
    frames = []
    for i, ans, has_skel in zip(rows, answers, skel):
        m = int(tel["mode"][i])
        pr, ph = tel["p_W_witness_robot"][i], tel["p_W_witness_human"][i]
        r_eff = float(tel["r_stop_eff"][i])
        truth = None
        msg = rec.truth_at(tel["utime"][i])
        if msg is not None and msg.human_present:
            truth = [(np.asarray(msg.part_a_W[p]), np.asarray(msg.part_b_W[p]), float(msg.part_radius[p]))
                     for p in range(len(msg.part_radius))]
        frames.append(dict(
            t=float(tel["t"][i]), utime=int(tel["utime"][i]),
            mode=runlog.MODES[m] if 0 <= m < len(runlog.MODES) else "FAULT",
            links_W=[np.asarray(T, dtype=np.float64) for T in ans["links_W"]],
            robot=ans["robot"], human=ans.get("human") if has_skel else None,
            witness=(pr, ph) if (_finite(pr) and _finite(ph)) else None,
            r_stop_eff=r_eff if math.isfinite(r_eff) and r_eff > 0 else None,
            tcp=tel["p_W_tcp"][i], truth=truth))
    tables = {"proxies_L": answers[0]["proxies_L"], "human_cfg": answers[0]["human_cfg"]} if answers else \
        geom.tables(gp["human"] or None)
    return frames, tables, gp

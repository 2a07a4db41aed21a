"""viz --live: the running system in a Meshcat viewer. Subscribes to FW_TELEMETRY (q, mode,
witness, r_stop_eff, TCP), HUMAN_SKELETON (the person, drawn with the firmware's capsules) and
SIM_TRUTH (the simulated person, when a simulator runs) and redraws at --rate Hz through a local
Meshcat server on loopback (its URL is printed). The human capsules of a skeleton are drawn
as the firmware builds them (fwcli capsules), from the last frame received: live mode shows the
bus, not the firmware's verdicts (the flight record has those; the static export uses them).
"""

import sys
import time

import numpy as np

from . import runlog, scene
from .fwgeom import FwGeom, Live


class LiveState:
    def __init__(self):
        self.tel = None
        self.skeleton = None
        self.truth = None
        self.manifest_text = None
        self.counts = {"FW_TELEMETRY": 0, "HUMAN_SKELETON": 0, "SIM_TRUTH": 0}


def _frame(st, gp, live):
    m = st.tel
    req = {"q": list(m.q), "T_W_B": gp["T_W_B"], "T_W_S": gp["T_W_S"]}
    if gp["human"]:
        req["human"] = gp["human"]
    skel = None
    if st.skeleton is not None and st.skeleton.valid:
        skel = np.asarray(st.skeleton.p_W, dtype=np.float64)
        if np.all(np.isfinite(skel)):
            req["skeleton"] = skel.tolist()
    ans = live.ask(req)
    mode = runlog.MODES[m.mode] if 0 <= m.mode < len(runlog.MODES) else "FAULT"
    pr, ph = np.asarray(m.p_W_witness_robot), np.asarray(m.p_W_witness_human)
    ok = np.all(np.isfinite(pr)) and np.all(np.isfinite(ph))
    truth = None
    if st.truth is not None and st.truth.human_present:
        truth = [(np.asarray(st.truth.part_a_W[p]), np.asarray(st.truth.part_b_W[p]), float(st.truth.part_radius[p]))
                 for p in range(len(st.truth.part_radius))]
    return dict(t=m.t, utime=m.utime, mode=mode, links_W=[np.asarray(T) for T in ans["links_W"]],
                robot=ans["robot"], human=ans.get("human") if "skeleton" in req else None,
                witness=(pr, ph) if ok else None,
                r_stop_eff=m.r_stop_eff if np.isfinite(m.r_stop_eff) and m.r_stop_eff > 0 else None,
                tcp=np.asarray(m.p_W_tcp), truth=truth)


def run(lcm_url=None, duration=None, rate_hz=20.0, snapshot=None, scenario=None, fwcli=None, say=print,
        vis=None):
    """Listen and draw until `duration` [s] (None: until interrupted). `snapshot`: write Meshcat's
    static HTML of the last drawn state there at the end. Returns the message counts."""
    import lcm
    from hrc import lcmt_fw_telemetry, lcmt_human_skeleton, lcmt_run_manifest, lcmt_sim_truth
    from .static import meshcat_server

    st = LiveState()
    lc = lcm.LCM(lcm_url) if lcm_url else lcm.LCM()

    def on(channel, decode, attr):
        def h(_ch, data):
            try:
                setattr(st, attr, decode(data))
                st.counts[channel] = st.counts.get(channel, 0) + 1
            except (ValueError, IOError):
                pass  # another type on the channel: ignored (spy shows it)
        lc.subscribe(channel, h)

    on("FW_TELEMETRY", lcmt_fw_telemetry.decode, "tel")
    on("HUMAN_SKELETON", lcmt_human_skeleton.decode, "skeleton")
    on("SIM_TRUTH", lcmt_sim_truth.decode, "truth")
    on("RUN_MANIFEST", lambda d: lcmt_run_manifest.decode(d).scenario_text, "manifest_text")

    sc = runlog.scenario_from_text(open(scenario, encoding="utf-8").read()) if scenario else {}
    gp = runlog.geometry_params(sc)
    geom = FwGeom(fwcli)
    tables = geom.tables(gp["human"] or None)
    live = Live(fwcli)
    lay = scene.Layout(tables, runlog.cell_model(), truth_radii=None)
    ctx = meshcat_server() if vis is None else _given(vis)
    with ctx as v:
        if vis is None:
            say(f"viz: open {v.url()} (Ctrl-C ends)")
        scene.draw_static(v, lay)
        shown, truth_drawn, last_vis = {}, False, {}
        t_end = None if duration is None else time.monotonic() + duration
        period = 1.0 / rate_hz
        try:
            while t_end is None or time.monotonic() < t_end:
                t_next = time.monotonic() + period
                while time.monotonic() < t_next:
                    lc.handle_timeout(max(1, int(1000 * (t_next - time.monotonic()))))
                if st.manifest_text and not sc:  # the run's own scenario, once fw_host announces it
                    sc = runlog.scenario_from_text(st.manifest_text)
                    gp = runlog.geometry_params(sc)
                if st.tel is None:
                    continue
                f = _frame(st, gp, live)
                if f["truth"] is not None and not truth_drawn:
                    lay.truth_radii = [r for _, _, r in f["truth"]]
                    scene.draw_truth(v, lay)
                    truth_drawn = True
                poses, visible = lay.state(f)
                for path, pose in poses.items():
                    v[path].set_transform(scene.matrix(pose))
                for path, on_ in visible.items():
                    if last_vis.get(path) != on_:
                        v[path].set_property("visible", bool(on_))
                        last_vis[path] = on_
                shown = f
        except KeyboardInterrupt:
            pass
        finally:
            live.close()
        if snapshot:
            with open(snapshot, "w", encoding="utf-8") as out:
                out.write(v.static_html())
    st.counts["drawn_t"] = shown.get("t") if shown else None
    return st.counts


class _given:
    def __init__(self, vis):
        self.vis = vis

    def __enter__(self):
        return self.vis

    def __exit__(self, *a):
        return False


def main_live(a):
    counts = run(lcm_url=a.lcm_url, duration=a.duration, rate_hz=a.rate, snapshot=a.snapshot,
                 scenario=a.scenario, fwcli=a.fwcli, say=lambda m: sys.stderr.write(m + "\n"))
    sys.stderr.write("viz: received " + ", ".join(f"{k} {v}" for k, v in counts.items() if k != "drawn_t") + "\n")
    return 0

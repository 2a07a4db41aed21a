"""scene.html: the run as a Meshcat animation, exported with Meshcat's own static HTML export
(the viewer's JavaScript and every scene command inlined: one file, no network needed).

A local Meshcat server (meshcat's zmq server, loopback only) is started for the export and stopped
after it. Animation time = controller time t [s] of the telemetry. Keys: every 1/fps and at every
supervisor mode change (runlog.sample_rows); visibility keys only where a value changes.
"""

import contextlib
import html
import io
import json

import numpy as np

from . import frames as frames_mod
from . import runlog, scene
from .fwgeom import FwGeom

SCALED = ("cyl", "witness", "stop_radius")  # parts whose scale changes per frame


@contextlib.contextmanager
def meshcat_server():
    """A meshcat Visualizer on its own loopback server; the server ends with the block."""
    import meshcat
    with contextlib.redirect_stdout(io.StringIO()):  # meshcat prints its URL
        vis = meshcat.Visualizer()
    try:
        yield vis
    finally:
        proc = getattr(vis.window, "server_proc", None)
        if proc is not None and proc.poll() is None:
            proc.terminate()
            try:
                proc.wait(timeout=10)
            except Exception:
                proc.kill()


def layout_for(rec, geom, fps):
    fr, tables, _ = frames_mod.build(rec, geom, fps)
    truth = next((f["truth"] for f in fr if f["truth"] is not None), None)
    lay = scene.Layout(tables, runlog.cell_model(), modes={f["mode"] for f in fr},
                       tcp_path=np.asarray([f["tcp"] for f in fr]),
                       truth_radii=[r for _, _, r in truth] if truth else None)
    return lay, fr


def animation(vis, lay, fr, fps):
    from meshcat.animation import Animation
    anim = Animation(default_framerate=fps)
    last_vis = {}
    for f in fr:
        poses, visible = lay.state(f)
        with anim.at_frame(vis, f["t"] * fps) as af:
            for path, (p, q, s) in poses.items():
                node = af[path]
                node.set_property("position", "vector3", p)
                node.set_property("quaternion", "quaternion", q)
                if path.split("/")[-1] in SCALED:
                    node.set_property("scale", "vector3", s)
            for path, v in visible.items():
                if last_vis.get(path) != v:
                    af[path].set_property("visible", "boolean", v)
                    last_vis[path] = v
    return anim


def overlay(fr, title):
    """A small legend (mode colours) and a readout of the animation time and mode, for a person
    looking at the page; window.hrcScene has the mode timeline for tools (the browser test)."""
    changes = [(fr[0]["t"], fr[0]["mode"])]
    for f in fr[1:]:
        if f["mode"] != changes[-1][1]:
            changes.append((f["t"], f["mode"]))
    first_hold = next((t for (t, m), (_, m0) in zip(changes[1:], changes) if m == "HOLD" and m0 != "HOLD"), None)
    data = {"title": title, "t0": fr[0]["t"], "t_end": fr[-1]["t"], "modes": changes, "first_hold_s": first_hold,
            "colors": {m: "#%06x" % c for m, c in scene.MODE_COLORS.items()}}
    legend = "".join(f"<span style='color:#{c:06x}'>&#9632;</span> {m} " for m, c in scene.MODE_COLORS.items())
    return (f"<div id='hrc-overlay' style='position:absolute;left:8px;bottom:8px;font:13px sans-serif;"
            f"background:rgba(255,255,255,0.8);padding:4px 8px;border-radius:4px'>"
            f"<b>{html.escape(title)}</b><br>human capsules by supervisor mode: {legend}<br>"
            f"<span id='hrc-readout'></span></div>\n<script>\nwindow.hrcScene = {json.dumps(data)};\n"
            "(function () {\n"
            "  function mode_at(t) { var m = hrcScene.modes[0][1];\n"
            "    for (var i = 0; i < hrcScene.modes.length; i++) { if (hrcScene.modes[i][0] <= t) m = hrcScene.modes[i][1]; }\n"
            "    return m; }\n"
            "  function tick() {\n"
            "    var a = window.viewer && viewer.animator, t = (a && a.actions.length) ? a.actions[0].time : 0;\n"
            "    document.getElementById('hrc-readout').textContent = 't = ' + t.toFixed(3) + ' s, mode ' + mode_at(t);\n"
            "    requestAnimationFrame(tick); }\n"
            "  requestAnimationFrame(tick);\n"
            "})();\n</script>\n")


def export(fw_log, out_html, bus_log=None, scenario=None, fps=30, fwcli=None, title=None):
    """Write out_html; returns (frames, the run's first HOLD time [s] or None)."""
    rec = runlog.read(fw_log, bus_log, scenario)
    geom = FwGeom(fwcli)
    lay, fr = layout_for(rec, geom, fps)
    with meshcat_server() as vis:
        scene.draw_static(vis, lay)
        vis.set_animation(animation(vis, lay, fr, fps), play=True, repetitions=1)
        page = vis.static_html()
    title = title or f"Run {rec.run_id or fw_log}"
    page = page.replace("<title>MeshCat</title>", f"<title>{html.escape(title)}</title>", 1)
    i = page.rfind("</body>")
    if i < 0:
        raise ValueError("meshcat static_html: no </body>")
    page = page[:i] + overlay(fr, title) + page[i:]
    with open(out_html, "w", encoding="utf-8") as f:
        f.write(page)
    return fr, runlog.first_hold_time(rec)

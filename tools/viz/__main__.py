"""viz: a run in 3D (Meshcat): the Panda, the firmware's proxies and human capsules (coloured by
supervisor mode), the witness segment, the effective stop radius and the TCP path.

    python -m viz RUN_DIR                 RUN_DIR/report/scene.html (+ scene.png at the first HOLD)
    python -m viz LOG --out FILE.html [--truth BUS.lcmlog] [--scenario FILE]
    python -m viz --live [--lcm-url URL] [--duration S] [--snapshot FILE.html]

With RUN_DIR the record is RUN_DIR/fw.lcmlog (the firmware's flight record: telemetry, and the
skeleton frames it accepted), SIM_TRUTH comes from RUN_DIR/run.lcmlog and the scenario from
RUN_DIR/scenario.ini (else the record's RUN_MANIFEST). scene.html is Meshcat's static export:
one self-contained file (viewer and animation inlined) that opens offline; its animation controls
(Open Controls > Animations: play, pause, time slider) replay the run on the controller's time axis.
scene.png is a headless-Chromium screenshot at the first stop (HOLD), or at the closest approach
when the run has none (report.html shows it); --no-shot skips it. The geometry comes from the
firmware through build/bin/fwcli capsules ($FWCLI), the link shapes from data/panda.urdf.
--live listens on the bus and draws the running system in a Meshcat viewer (URL on stderr).
Errors end with one line 'viz: error: ...' and exit status 2.
"""

import argparse
import os
import sys

TOOL = "viz"


def parser():
    p = argparse.ArgumentParser(prog=TOOL, description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__.split("\n\n", 2)[2])
    p.add_argument("log", nargs="?", metavar="RUN_DIR|LOG", help="make-run directory, or a flight record")
    p.add_argument("--out", metavar="FILE", help="scene HTML to write (default RUN_DIR/report/scene.html)")
    p.add_argument("--truth", metavar="BUS_LOG", help="bus log with SIM_TRUTH (default RUN_DIR/run.lcmlog)")
    p.add_argument("--scenario", metavar="FILE", help="scenario INI (default RUN_DIR/scenario.ini or the manifest's)")
    p.add_argument("--fps", type=float, default=30.0, help="animation key rate [1/s] (default 30)")
    p.add_argument("--no-shot", action="store_true", help="no scene.png screenshot")
    p.add_argument("--fwcli", metavar="PATH", help="fwcli binary (default $FWCLI or build/bin/fwcli)")
    p.add_argument("--live", action="store_true", help="draw the running system from the bus")
    p.add_argument("--lcm-url", metavar="URL", help="--live: LCM URL (default: lcm's)")
    p.add_argument("--duration", type=float, metavar="S", help="--live: stop after S seconds")
    p.add_argument("--rate", type=float, default=20.0, metavar="HZ", help="--live: redraw rate (default 20)")
    p.add_argument("--snapshot", metavar="FILE", help="--live: write the last state as static HTML at the end")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")
    return p


def _inputs(a):
    if os.path.isdir(a.log):
        fw = os.path.join(a.log, "fw.lcmlog")
        if not os.path.exists(fw):
            raise OSError(f"{a.log}: no fw.lcmlog (not a make-run directory)")
        bus = a.truth or os.path.join(a.log, "run.lcmlog")
        sc = a.scenario or os.path.join(a.log, "scenario.ini")
        out = a.out or os.path.join(a.log, "report", "scene.html")
        return fw, bus if os.path.exists(bus) else None, sc if os.path.exists(sc) else None, out
    if not a.out:
        raise ValueError("--out FILE is needed when LOG is a file")
    return a.log, a.truth, a.scenario, a.out


def shot_time(fr, first_hold):
    """(t [s], why) of the hero screenshot: the first HOLD, else the smallest witness distance."""
    if first_hold is not None:
        return first_hold + 0.0005, "first stop (HOLD)"
    best = None
    for f in fr:
        w = f["witness"]
        if w is not None:
            d = float(((w[0] - w[1]) ** 2).sum() ** 0.5)
            if best is None or d < best[0]:
                best = (d, f["t"])
    if best is not None:
        return best[1], "closest approach (no stop)"
    return fr[len(fr) // 2]["t"], "middle of the run (no person)"


def main(argv=None):
    a = parser().parse_args(argv)
    say = (lambda m: None) if a.quiet else (lambda m: sys.stderr.write(f"{TOOL}: {m}\n"))
    warn = lambda m: sys.stderr.write(f"{TOOL}: warning: {m}\n")  # noqa: E731 (even with --quiet)
    if a.live:
        from .live import main_live
        return main_live(a)
    if not a.log:
        raise ValueError("give a RUN_DIR or LOG, or --live")
    from . import shot, static
    fw, bus, sc, out = _inputs(a)
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    fr, first_hold = static.export(fw, out, bus_log=bus, scenario=sc, fps=a.fps, fwcli=a.fwcli)
    say(f"wrote {out} ({len(fr)} key frames, {fr[-1]['t'] - fr[0]['t']:.2f} s)")
    if a.no_shot:
        return 0
    why_not = shot.available()
    if why_not:
        warn(f"no screenshot: {why_not}")
        return 0
    t, why = shot_time(fr, first_hold)
    res = shot.render(out, [t])
    png = os.path.join(os.path.dirname(os.path.abspath(out)), "scene.png")
    with open(png, "wb") as f:
        f.write(res["png"][0])
    errors = [txt for typ, txt in res["console"] if typ == "error"] + res["page_errors"]
    for e in errors:
        warn(f"browser console: {e}")
    say(f"wrote {png} at t = {t:.3f} s, {why} (WebGL: {res['info']['renderer']})")
    return 0


def run_tool(argv):
    try:
        return main(argv)
    except (ValueError, OSError, KeyError) as e:
        sys.stderr.write(f"{TOOL}: error: {e}\n")
        return 2


if __name__ == "__main__":
    sys.exit(run_tool(sys.argv[1:]))

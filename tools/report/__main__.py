"""report: turn a run into DIR/signals.csv, plots, summary tables and a report page.

    python -m report RUN_DIR                         a make-run directory: fw.lcmlog + run.lcmlog
    python -m report LOG --out DIR [--truth BUS.lcmlog] [--scenario FILE]

With RUN_DIR, the telemetry comes from the firmware's flight record RUN_DIR/fw.lcmlog, SIM_TRUTH
from the bus log RUN_DIR/run.lcmlog (aligned by utime), the scenario from RUN_DIR/scenario.ini,
and the report goes to RUN_DIR/report. Both logs are checked for completeness first
(report/completeness.py): a gap in either is stated at the top of the report and in
manifest.json, never silently computed over. Writes DIR/signals.csv (one row per FW_TELEMETRY
tick, thesis §5.4.1 columns, SI units in the header), DIR/*.png, DIR/summary.json,
DIR/report.md, DIR/report.html, DIR/manifest.json and DIR/SHA256SUMS (sha256sum -c format,
thesis §5.4.2). Prints one line 'completed=yes|no|n/a t=... s stops=N d_min_true=... m
lost=fw:N,bus:N' on stdout. The completion rule is in report/metrics.py (LSPB: s reached 1 and
the last mode is TRACK/CAUTION). Without a scenario the thresholds and caps take the design
defaults. Progress on stderr; a bad input ends with one line 'report: error: ...' and exit
status 2; an incomplete firmware record gives exit status 3 after the report is written.
"""

import argparse
import json
import math
import os
import sys

from . import completeness, load, metrics, page, plots, signals
from .manifest import write_manifest, write_sums

TOOL = "report"


def parser():
    p = argparse.ArgumentParser(prog=TOOL, description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__.split("\n\n", 2)[2])
    p.add_argument("log", metavar="RUN_DIR|LOG", help="make-run directory, or an LCM log with FW_TELEMETRY")
    p.add_argument("--out", metavar="DIR", help="report directory to write (default RUN_DIR/report)")
    p.add_argument("--truth", metavar="BUS_LOG", help="log with SIM_TRUTH when LOG is a flight record")
    p.add_argument("--scenario", metavar="FILE", help="scenario INI of the run (thresholds, caps, goal)")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")
    return p


def _inputs(a):
    """(telemetry log, truth log, scenario, out dir) from the arguments."""
    if os.path.isdir(a.log):
        fw = os.path.join(a.log, "fw.lcmlog")
        bus = os.path.join(a.log, "run.lcmlog")
        if not os.path.exists(fw):
            raise OSError(f"{a.log}: no fw.lcmlog (not a make-run directory)")
        sc = a.scenario or (os.path.join(a.log, "scenario.ini") if os.path.exists(os.path.join(a.log, "scenario.ini"))
                            else None)
        return fw, (a.truth or (bus if os.path.exists(bus) else None)), sc, a.out or os.path.join(a.log, "report")
    if not a.out:
        raise ValueError("--out DIR is needed when LOG is a file")
    return a.log, a.truth, a.scenario, a.out


def _checks(tel_log, truth_log, say):
    """Completeness of the logs: [(role, Completeness)]."""
    out = []
    is_record = False
    import lcm
    for i, ev in enumerate(lcm.EventLog(tel_log, "r")):
        if ev.channel == "FW_INPUT_VERDICT":
            is_record = True
            break
        if i > 2000:
            break
    c = completeness.check_record(tel_log) if is_record else completeness.check_bus(tel_log)
    out.append(("fw" if is_record else "bus", c))
    if truth_log and truth_log != tel_log:
        out.append(("bus", completeness.check_bus(truth_log)))
    for _, c in out:
        say(c.line())
    return out


def _json_safe(v):
    if isinstance(v, float) and not math.isfinite(v):
        return None
    if isinstance(v, dict):
        return {k: _json_safe(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_json_safe(x) for x in v]
    return v


def _run_manifest(tel_log):
    """The RUN_MANIFEST of a flight record (its first event) as a dict without the scenario text,
    or None."""
    import lcm
    from hrc import lcmt_run_manifest
    for ev in lcm.EventLog(tel_log, "r"):
        if ev.channel == "RUN_MANIFEST":
            m = lcmt_run_manifest.decode(ev.data)
            return {k: getattr(m, k) for k in ("run_id", "git_commit", "git_dirty", "scenario_path", "scenario_hash",
                                               "trace_path", "trace_hash", "seed", "control_period", "cell_id",
                                               "skeleton_source_id", "task_source_id", "seq_window", "auth", "hal")}
        break
    return None


def summary_line(s, checks=()):
    c = "n/a" if s["completed"] is None else ("yes" if s["completed"] else "no")
    t = s["t_complete_s"] if s["completed"] else s["t_end_s"]
    d = s["d_min_true_m"]
    line = f"completed={c} t={t:.3f} s stops={s['stops']} d_min_true={'n/a' if not math.isfinite(d) else f'{d:.4f}'} m"
    if checks:
        line += " lost=" + ",".join(f"{role}:{ch.lost}" for role, ch in checks)
    man = s.get("run_manifest") or {}
    if man.get("auth", "").startswith("none"):
        line += " auth=OFF(--insecure-no-auth)"  # a development run: a reviewer must see it
    return line


def main(argv=None):
    a = parser().parse_args(argv)
    say = (lambda m: None) if a.quiet else (lambda m: sys.stderr.write(f"{TOOL}: {m}\n"))
    tel_log, truth_log, scenario, out = _inputs(a)
    sc = load.read_scenario(scenario)
    checks = _checks(tel_log, truth_log, say)
    say(f"reading {tel_log}" + (f" and {truth_log}" if truth_log else ""))
    run = load.read_run(tel_log, truth_log)
    say(f"{len(run)} telemetry ticks, {run.truth_d.size} SIM_TRUTH steps")
    os.makedirs(out, exist_ok=True)
    cfg = metrics.config(sc, run)
    d_true, v_tcp = signals.write(os.path.join(out, "signals.csv"), run)
    say("wrote signals.csv")
    made = plots.make_all(out, run, cfg, d_true, v_tcp)
    say(f"wrote {len(made)} plots")
    s = metrics.summarize(run, cfg)
    s["records"] = {role: c.as_dict() for role, c in checks}
    s["run_manifest"] = _run_manifest(tel_log)
    with open(os.path.join(out, "summary.json"), "w", encoding="utf-8") as f:
        json.dump(_json_safe(s), f, indent=1, allow_nan=False)
    tabs = page.tables(s)
    title = f"Run report: {os.path.basename(os.path.dirname(os.path.abspath(tel_log)))}"
    if sc.get("scenario.name"):
        title += f" ({sc['scenario.name']})"
    record_notes = [("Record complete: " if (c.lost == 0 and c.finished) else "RECORD INCOMPLETE: ") + c.line()
                    for _, c in checks]
    if (s["run_manifest"] or {}).get("auth", "").startswith("none"):
        record_notes.append("SAFETY INPUTS NOT AUTHENTICATED: fw_host ran with --insecure-no-auth (development only).")
    notes = record_notes + [
        f"Telemetry from {tel_log}; SIM_TRUTH from {truth_log or tel_log}; scenario "
        f"{scenario or '(none: design defaults)'}; {len(run)} ticks of {s['period_s']:g} s.",
        "Completion: " + metrics.__doc__.split("\n\n")[1].replace("\n", " ")]
    scene = {k: name for k, name in (("html", "scene.html"), ("png", "scene.png"))
             if os.path.exists(os.path.join(out, name))}  # tools/viz's, when it ran first (make run)
    with open(os.path.join(out, "report.md"), "w", encoding="utf-8") as f:
        f.write(page.markdown(title, tabs, made, notes, scene))
    with open(os.path.join(out, "report.html"), "w", encoding="utf-8") as f:
        f.write(page.html_page(title, tabs, made, notes, scene))
    write_manifest(os.path.join(out, "manifest.json"), tel_log, scenario, run, s, cfg,
                   records={role: c.as_dict() for role, c in checks}, truth_log=truth_log, run_manifest=s["run_manifest"])
    write_sums(out)
    say(f"wrote {out}/report.html")
    print(summary_line(s, checks))
    fw_incomplete = any(role == "fw" and (c.lost or not c.finished) for role, c in checks)
    return 3 if fw_incomplete else 0


def run_tool(argv):
    try:
        return main(argv)
    except (ValueError, OSError, KeyError) as e:
        sys.stderr.write(f"{TOOL}: error: {e.args[0] if isinstance(e, KeyError) and e.args else e}\n")
        return 2


if __name__ == "__main__":
    sys.exit(run_tool(sys.argv[1:]))

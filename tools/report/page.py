"""The summary tables (thesis Tables 6.3, 6.5, 6.7, 6.8, 6.10-6.13) as markdown and HTML, and
the report page that shows them with the plots."""

import html
import math


def _f(v, fmt="{:.4g}"):
    if v is None:
        return "n/a"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float) and not math.isfinite(v):
        return "n/a"
    if isinstance(v, float):
        return fmt.format(v)
    if isinstance(v, list):
        return ", ".join(_f(x, "{:.3f}") for x in v) if v else "none"
    return str(v)


def tables(s):
    """[(title, header, rows)]."""
    cap = s["cap_fraction"]
    outcome = ("Run outcomes (Tables 6.3, 6.5, 6.7, 6.8)", ("metric", "value"), [
        ("Completed (rule in report/metrics.py)", _f(s["completed"])),
        ("Time to complete [s]", _f(s["t_complete_s"])),
        ("Run length [s]", _f(s["t_end_s"])),
        ("Final distance to goal [m]", _f(s["final_goal_distance_m"])),
        ("Min distance, firmware d_min [m]", _f(s["d_min_fw_m"])),
        ("Min distance, firmware d_raw [m]", _f(s["d_raw_min_m"])),
        ("Min true clearance (SIM_TRUTH) [m]", _f(s["d_min_true_m"])),
        ("Stops (entries into HOLD)", _f(s["stops"])),
        ("Stop times [s]", _f(s["stop_times_s"])),
        ("Releases (HOLD -> RECOVERY)", _f(s["releases"])),
        ("Release times [s]", _f(s["release_times_s"])),
        ("Time in HOLD [s]", _f(s["time_in_hold_s"])),
        ("Approaches (inside r_caution) / stops per approach", f"{s['approaches']} / {_f(s['stops_per_approach'])}"),
        ("Time at reduced speed (SSM k < 1) [s] / smallest k", f"{_f(s['time_reduced_speed_s'])} / {_f(s['ssm_k_min'])}"),
        ("kappa median / max [-]", f"{_f(s['kappa_median'])} / {_f(s['kappa_max'])}"),
        ("sigma_min min [-]", _f(s["sigma_min_min"])),
        ("Peak joint-rate norm [rad/s]", _f(s["dq_cmd_peak_radps"])),
        ("Avg / peak v_tcp [m/s]", f"{_f(s['v_tcp_avg_mps'])} / {_f(s['v_tcp_peak_mps'])}"),
        ("Path length [m]", _f(s["path_length_m"])),
        ("Overruns", _f(s["overruns"])),
    ])
    caps = ("Limiter activity (Tables 6.3, 6.7, 6.8): fraction of ticks [%]", ("limiter", "ticks [%]"),
            [(k, _f(100.0 * v, "{:.2f}")) for k, v in cap.items()])
    leak = ("Null-space leak (Tables 6.5, 6.9)", ("quantity", "median", "p95"), [
        ("leak before projection [-]", _f(s["leak_pre_median"]), _f(s["leak_pre_p95"])),
        ("leak after projection [-]", _f(s["leak_post_median"]), _f(s["leak_post_p95"])),
        ("reduction ratio (median pre / post, where active)", _f(s["leak_reduction"]), ""),
    ])
    drift = ("TCP lock quality (Table 6.10)", ("TCP_RMS_mm", "TCP_Max_mm"),
             [(_f(s["tcp_drift_rms_mm"]), _f(s["tcp_drift_max_mm"]))])
    joints = ("Per-joint motion and constraint bindings (Tables 6.11, 6.13)",
              ("joint", "dq_RMS_deg", "dq_Max_deg", "speed_binds", "step_binds", "joint_binds"),
              [(f"J{i + 1}", _f(s["joint_rms_deg"][i], "{:.3f}"), _f(s["joint_peak_deg"][i], "{:.3f}"),
                str(s["binds"]["speed"][i]), str(s["binds"]["step"][i]), str(s["binds"]["joint"][i]))
               for i in range(7)]
              + [("Totals", "", "", str(sum(s["binds"]["speed"])), str(sum(s["binds"]["step"])),
                  str(sum(s["binds"]["joint"])))])
    prox = ("Proximity (Table 6.12)", ("dmin_min_m", "dmin_true_min_m", "leak_post_max"),
            [(_f(s["d_min_fw_m"]), _f(s["d_min_true_m"]), _f(s["leak_post_max"]))])
    return [outcome, caps, leak, drift, joints, prox]


SCENE_CAPTION = ("The run in 3D (tools/viz) at the first stop (HOLD), or at the closest approach when there is "
                 "none: human capsules coloured by supervisor mode")


def markdown(title, tabs, plots, notes, scene=None):
    out = [f"# {title}", ""] + notes + [""]
    if scene and scene.get("png"):
        out += [f"![{SCENE_CAPTION}]({scene['png']})", ""]
    if scene and scene.get("html"):
        out += [f"3D replay: [{scene['html']}]({scene['html']}) (opens offline)", ""]
    for name, head, rows in tabs:
        out += [f"## {name}", "", "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
        out += ["| " + " | ".join(r) + " |" for r in rows] + [""]
    out += ["## Plots", ""] + [f"![{cap}]({png})" for png, cap in plots] + [""]
    return "\n".join(out)


def html_page(title, tabs, plots, notes, scene=None):
    """scene: {"html": "scene.html", "png": "scene.png"} (tools/viz's files, either may be absent)."""
    e = html.escape
    out = ["<!DOCTYPE html>", "<html><head><meta charset='utf-8'>", f"<title>{e(title)}</title>",
           "<style>body{font-family:sans-serif;max-width:1000px;margin:auto}table{border-collapse:collapse;"
           "margin-bottom:1em}td,th{border:1px solid #bbb;padding:2px 8px;text-align:left}</style>",
           "</head><body>", f"<h1>{e(title)}</h1>"]
    scene = scene or {}
    if scene.get("png"):
        img = f"<img src='{e(scene['png'])}' alt='{e(SCENE_CAPTION)}' style='max-width:100%'>"
        if scene.get("html"):
            img = f"<a href='{e(scene['html'])}'>{img}</a>"
        out.append(f"<figure id='hero'>{img}<figcaption>{e(SCENE_CAPTION)}</figcaption></figure>")
    if scene.get("html"):
        out.append(f"<p><a href='{e(scene['html'])}'>3D replay of the run</a> (Meshcat, one file, opens offline: "
                   "Open Controls &gt; Animations for play, pause and the time slider)</p>")
    out += [f"<p>{e(n)}</p>" for n in notes]
    for name, head, rows in tabs:
        out += [f"<h2>{e(name)}</h2>", "<table>", "<tr>" + "".join(f"<th>{e(h)}</th>" for h in head) + "</tr>"]
        out += ["<tr>" + "".join(f"<td>{e(c)}</td>" for c in r) + "</tr>" for r in rows]
        out.append("</table>")
    out.append("<h2>Plots</h2>")
    out += [f"<figure><img src='{e(png)}' alt='{e(cap)}'><figcaption>{e(cap)}</figcaption></figure>"
            for png, cap in plots]
    out.append("</body></html>")
    return "\n".join(out)

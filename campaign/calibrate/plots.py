"""The sweep's plots: the Pareto front and the effect of each parameter (one panel each)."""
from __future__ import annotations

from pathlib import Path

from campaign.calibrate import design

# (scenario key, axis label) of every swept key, in the order of the panels
SWEPT = (("r_stop_m", "r_stop [m]"), ("r_release_m", "r_release [m]"), ("t_release_s", "T_release [s]"),
         ("r_caution_m", "r_caution [m]"), ("h_caution_m", "h_caution [m]"), ("t_caution_s", "T_caution [s]"),
         ("v_human_mps", "v_h assumed [m/s]"), ("period_s", "control period [ms] (0: drawn 1/2/5)"))


def _style(p: dict, rec: str | None):
    if p["name"] == rec:
        return dict(marker="*", s=160, c="tab:red", zorder=5)
    if p["name"] == "thesis":
        return dict(marker="D", s=60, c="tab:green", zorder=4)
    if p["feasible"]:
        return dict(marker="o", s=30, c="tab:blue", zorder=3)
    return dict(marker="x", s=25, c="0.6", zorder=2)


def pareto_plot(out: Path, points: list[dict], sel: dict) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 4.4), dpi=100)
    rec = sel["recommended"]
    for p in points:
        m = p["metrics"]
        if m["t_complete_median_s"] is None or m["d_true_min_p5_m"] is None:
            continue
        ax.scatter(m["t_complete_median_s"], m["d_true_min_p5_m"], **_style(p, rec))
    front = sorted((p for p in points if p["name"] in sel["pareto"]), key=lambda p: p["metrics"]["t_complete_median_s"])
    if front:
        ax.plot([p["metrics"]["t_complete_median_s"] for p in front], [p["metrics"]["d_true_min_p5_m"] for p in front],
                "-", c="tab:blue", lw=1, alpha=0.6, label=f"Pareto front ({len(front)} points, 4 objectives)")
    for label, st in (("feasible", dict(marker="o", c="tab:blue")), ("infeasible", dict(marker="x", c="0.6")),
                      ("thesis' settings", dict(marker="D", c="tab:green")), ("recommended", dict(marker="*", c="tab:red"))):
        ax.scatter([], [], label=label, **st)
    ax.set_xlabel("time to complete, median over completed S1-S4 episodes [s]")
    ax.set_ylabel("minimum true clearance, 5th percentile [m]")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "pareto.png")
    plt.close(fig)


def effects_plot(out: Path, points: list[dict], sel: dict, metric: str, label: str, name: str) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 4, figsize=(13, 6), dpi=90)
    rec = sel["recommended"]
    for ax, (key, xlabel) in zip(axes.flat, SWEPT):
        for p in points:
            y = p["metrics"].get(metric)
            if y is None or p.get("breaks"):
                continue
            x = design.value_of(p, key)
            x = 0.0 if x is None else (x * 1e3 if key == "period_s" else x)
            ax.scatter(x, y, **_style(p, rec))
        ax.set_xlabel(xlabel)
        ax.grid(alpha=0.3)
    for ax in axes[:, 0]:
        ax.set_ylabel(label)
    fig.suptitle(f"{label}: effect of each swept parameter (blue feasible, grey x infeasible, "
                 "green thesis, red star recommended)", fontsize=9)
    fig.tight_layout()
    fig.savefig(out / name)
    plt.close(fig)


def write_plots(out: Path, points: list[dict], sel: dict) -> list[str]:
    pareto_plot(out, points, sel)
    effects_plot(out, points, sel, "t_complete_median_s", "time to complete, median [s]", "effect_time.png")
    effects_plot(out, points, sel, "d_true_min_p5_m", "min true clearance p5 [m]", "effect_clearance.png")
    effects_plot(out, points, sel, "stops_per_approach", "stops per approach", "effect_stops.png")
    return ["pareto.png", "effect_time.png", "effect_clearance.png", "effect_stops.png"]

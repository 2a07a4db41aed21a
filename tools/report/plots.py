"""The run's PNG plots (matplotlib Agg), one figure per aspect of Chapter 6."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .load import MODES  # noqa: E402

MODE_COLORS = ("#999999", "#4caf50", "#ffc107", "#f44336", "#2196f3", "#000000")


def _ribbon(ax, t, mode):
    """Mode ribbon along the bottom of an axis."""
    if not len(t):
        return
    edges = np.nonzero(np.diff(mode))[0] + 1
    starts = np.concatenate(([0], edges))
    ends = np.concatenate((edges, [len(t) - 1]))
    seen = set()
    for a, b in zip(starts, ends):
        m = int(mode[a])
        label = MODES[m] if m not in seen and 0 <= m < len(MODES) else None
        seen.add(m)
        ax.axvspan(t[a], t[b], ymin=0, ymax=0.04, color=MODE_COLORS[m % len(MODE_COLORS)], label=label, lw=0)


def _save(fig, path):
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def make_all(out_dir, run, cfg, d_true, v_tcp):
    """Writes the PNGs; returns [(file name, caption)]."""
    tel, t = run.tel, run.tel["t"]
    mode = tel["mode"].astype(int)
    made = []

    fig, ax = plt.subplots(figsize=(9, 4))
    ax.plot(t, tel["d_min"], label="d_min (firmware, conditioned)")
    ax.plot(t, tel["d_raw"], lw=0.6, alpha=0.7, label="d_raw (firmware)")
    if np.isfinite(d_true).any():
        ax.plot(t, d_true, lw=0.8, label="true clearance (SIM_TRUTH)")
    ax.plot(t, tel["r_stop_eff"], "r--", lw=0.8, label="effective stop radius")
    ax.axhspan(0, cfg["r_stop"], color="red", alpha=0.08, label=f"stop band (r_stop {cfg['r_stop']:g} m)")
    ax.axhspan(cfg["r_stop"], cfg["r_release"], color="orange", alpha=0.12, label=f"release band (to {cfg['r_release']:g} m)")
    _ribbon(ax, t, mode)
    ax.set(xlabel="t [s]", ylabel="distance [m]", title="Robot-human distance, bands and supervisor mode")
    ax.set_ylim(bottom=0)
    ax.legend(fontsize=7, loc="upper right", ncol=2)
    _save(fig, f"{out_dir}/distance.png")
    made.append(("distance.png", "Distance with the stop/release bands and the mode ribbon"))

    fig, ax = plt.subplots(figsize=(9, 3.5))
    ax.plot(t, v_tcp, label="|v_tcp| (from the TCP positions)")
    ax.plot(t, np.linalg.norm(tel["twist_B_cmd"][:, :3], axis=1), lw=0.7, label="|v| commanded")
    ax.axhline(cfg["v_cap"], color="r", ls="--", label=f"cap {cfg['v_cap']:g} m/s")
    ax.set(xlabel="t [s]", ylabel="speed [m/s]", title="TCP speed vs cap")
    ax.legend(fontsize=7)
    _save(fig, f"{out_dir}/tcp_speed.png")
    made.append(("tcp_speed.png", "TCP speed vs cap"))

    fig, (a1, a2) = plt.subplots(2, 1, figsize=(9, 5), sharex=True)
    a1.plot(t, tel["kappa"])
    a1.set(ylabel="kappa [-]", title="Conditioning of the task Jacobian")
    a2.plot(t, tel["sigma_min"], color="C1")
    a2.set(xlabel="t [s]", ylabel="sigma_min [-]")
    _save(fig, f"{out_dir}/conditioning.png")
    made.append(("conditioning.png", "kappa and sigma_min"))

    fig, ax = plt.subplots(figsize=(9, 4))
    for i in range(7):
        ax.plot(t, tel["dq_cmd"][:, i], lw=0.8, label=f"dq_cmd{i + 1}")
    for c in (cfg["joint_cap"], -cfg["joint_cap"]):
        ax.axhline(c, color="r", ls="--", lw=0.8)
    ax.set(xlabel="t [s]", ylabel="joint rate [rad/s]", title=f"Joint rates vs cap (±{cfg['joint_cap']:g} rad/s)")
    ax.legend(fontsize=7, ncol=4)
    _save(fig, f"{out_dir}/joint_rates.png")
    made.append(("joint_rates.png", "Per-joint commanded rates vs caps"))

    fig, ax = plt.subplots(figsize=(9, 3.5))
    floor = 1e-18
    ax.semilogy(t, np.maximum(tel["leak_pre"], floor), label="leak before projection")
    ax.semilogy(t, np.maximum(tel["leak_post"], floor), label="leak after projection")
    ax.axhline(1e-6, color="r", ls="--", lw=0.8, label="LEAK_THR 1e-6")
    ax.set(xlabel="t [s]", ylabel="||J N qdot_bias|| [-]", title="Null-space leak before/after the projection")
    ax.legend(fontsize=7)
    _save(fig, f"{out_dir}/leak.png")
    made.append(("leak.png", "Leak before/after projection"))

    if np.isfinite(tel["s"]).any():
        fig, (a1, a2) = plt.subplots(2, 1, figsize=(9, 5), sharex=True)
        a1.plot(t, tel["s"])
        _ribbon(a1, t, mode)
        a1.set(ylabel="s [-]", title="LSPB progress")
        a2.plot(t, tel["sdot"], color="C1")
        a2.set(xlabel="t [s]", ylabel="sdot [1/s]")
        _save(fig, f"{out_dir}/lspb.png")
        made.append(("lspb.png", "LSPB s and sdot"))

    k, v_allow, d = tel["ssm_k"], tel["v_allow"], tel["d_min"]
    person = np.isfinite(d) & np.isfinite(k)
    if person.any():
        fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4))
        a1.scatter(d[person], k[person], s=2, c=t[person], cmap="viridis")
        a1.axvline(cfg["r_stop"], color="r", ls="--", lw=0.8, label=f"r_stop {cfg['r_stop']:g} m")
        a1.axvline(cfg["r_caution"], color="orange", ls="--", lw=0.8, label=f"r_caution {cfg['r_caution']:g} m")
        a1.set(xlabel="conditioned separation d_min [m]", ylabel="SSM time scale k [-]",
               title="k against the separation (colour: time)")
        a1.legend(fontsize=7)
        va = np.where(v_allow < 999.0, v_allow, np.nan)
        a2.scatter(d[person], va[person], s=2, c=t[person], cmap="viridis")
        a2.axvline(cfg["r_stop"], color="r", ls="--", lw=0.8)
        a2.set(xlabel="conditioned separation d_min [m]", ylabel="v_allow [m/s]",
               title="Allowed speed toward the person (S_p fits d_min)")
        _save(fig, f"{out_dir}/ssm.png")
        made.append(("ssm.png", "Continuous SSM: time scale k and allowed speed v_allow against the separation"))

    fig, ax = plt.subplots(figsize=(9, 3.5))
    ax.plot(t, np.linalg.norm(tel["p_W_tcp"] - tel["p_W_tcp"][0], axis=1) * 1e3)
    ax.set(xlabel="t [s]", ylabel="|p_tcp - p_tcp(0)| [mm]", title="TCP drift from the start (S5 lock quality)")
    _save(fig, f"{out_dir}/tcp_drift.png")
    made.append(("tcp_drift.png", "TCP drift from the start"))
    return made

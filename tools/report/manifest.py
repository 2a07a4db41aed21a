"""DIR/manifest.json (what produced the run directory, §5.4.4) and DIR/SHA256SUMS (§5.4.2)."""

import datetime
import hashlib
import json
import os
import subprocess

SUMS = "SHA256SUMS"


def sha256(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def _git(args):
    try:
        r = subprocess.run(["git"] + args, capture_output=True, text=True, timeout=10)
        return r.stdout.strip() if r.returncode == 0 else None
    except (OSError, subprocess.SubprocessError):
        return None


def write_manifest(path, log, scenario, run, s, cfg, records=None, truth_log=None, run_manifest=None):
    tel = run.tel
    m = {
        "tool": "report",
        "created_utc": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "log": {"path": os.path.abspath(log), "bytes": os.path.getsize(log), "sha256": sha256(log),
                "channels": run.counts},
        "truth_log": ({"path": os.path.abspath(truth_log), "bytes": os.path.getsize(truth_log),
                       "sha256": sha256(truth_log)} if truth_log else None),
        "records": records or {},
        "run_manifest": run_manifest,
        "scenario": ({"path": os.path.abspath(scenario), "sha256": sha256(scenario)} if scenario else None),
        "scenario_id": int(tel["scenario"][0]) if len(run) else None,
        "ticks": len(run), "period_s": s["period_s"],
        "tick_first": int(tel["tick"][0]), "tick_last": int(tel["tick"][-1]),
        "thresholds": {"r_stop_m": cfg["r_stop"], "r_release_m": cfg["r_release"], "accept_m": cfg["accept"],
                       "joint_cap_radps": cfg["joint_cap"], "v_cap_mps": cfg["v_cap"]},
        "git_commit": _git(["rev-parse", "HEAD"]),
        "git_dirty": (_git(["status", "--porcelain"]) or "") != "",
    }
    with open(path, "w", encoding="utf-8") as f:
        json.dump(m, f, indent=1)


def write_sums(out_dir):
    names = sorted(n for n in os.listdir(out_dir) if n != SUMS and os.path.isfile(os.path.join(out_dir, n)))
    with open(os.path.join(out_dir, SUMS), "w", encoding="utf-8") as f:
        for n in names:
            f.write(f"{sha256(os.path.join(out_dir, n))}  {n}\n")

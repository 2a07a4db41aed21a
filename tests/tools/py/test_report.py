"""report (tools/report): on a real run directory (the firmware's flight record fw.lcmlog and the
bus log run.lcmlog) it writes the §5.4.1 columns, the plots, the tables, a manifest and
checksums, states the completeness of both logs first, and its summary numbers equal the ones
computed here from the logs; an incomplete flight record is stated and fails (exit 3); on a
synthetic log with a known timeline it applies the documented completion and stop rules."""

import csv
import hashlib
import json
import math
import os
import subprocess
import sys

import lcm
import matplotlib.image as mpimg
import pytest

from report import record

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
# The generated LCM Python types (mk/tools.mk exports LCMTYPES_PY; else $FW_BUILD/lcmtypes/python).
_BUILD = os.path.join(ROOT, os.environ.get("FW_BUILD", "build"))
sys.path.insert(0, os.path.abspath(os.environ.get("LCMTYPES_PY", os.path.join(_BUILD, "lcmtypes", "python"))))
SCEN = os.path.join(ROOT, "data", "scenarios", "s4.ini")
PNGS = ("distance.png", "tcp_speed.png", "conditioning.png", "joint_rates.png", "leak.png", "lspb.png",
        "tcp_drift.png")
COLUMNS = (["t [s]", "mode [-]", "task_enabled [-]", "d_min [m]", "r_stop_eff [m]", "s [-]", "sdot [1/s]",
            "tcp_x [m]", "tcp_y [m]", "tcp_z [m]"] + [f"q{i} [rad]" for i in range(1, 8)]
           + [f"dq_cmd{i} [rad/s]" for i in range(1, 8)]
           + ["sigma_min [-]", "kappa [-]", "damping_lambda [-]", "leak_pre [-]", "leak_post [-]", "d_true [m]"])


def run_report(log, out, *extra):
    env = dict(os.environ, MPLBACKEND="Agg")
    env["PYTHONPATH"] = os.pathsep.join(sys.path)
    return subprocess.run([sys.executable, "-m", "report", log, "--out", out, "--quiet", *extra],
                          capture_output=True, text=True, env=env, cwd=ROOT, timeout=300)


def decode_log(path):
    """(telemetry, truth) of a log, or of a run directory (fw.lcmlog and run.lcmlog)."""
    from hrc import lcmt_fw_telemetry, lcmt_sim_truth
    tel, truth = [], []
    paths = [os.path.join(path, "fw.lcmlog"), os.path.join(path, "run.lcmlog")] if os.path.isdir(path) else [path]
    for i, p in enumerate(paths):
        for ev in lcm.EventLog(p, "r"):
            if ev.channel == "FW_TELEMETRY" and i == 0:
                tel.append(lcmt_fw_telemetry.decode(ev.data))
            elif ev.channel == "SIM_TRUTH" and (i == 1 or len(paths) == 1):
                truth.append(lcmt_sim_truth.decode(ev.data))
    return tel, truth


def hold_entries(modes):
    return sum(1 for a, b in zip(modes, modes[1:]) if b == 3 and a != 3)


def parse_line(line):
    kv = dict(p.split("=", 1) for p in line.replace(" s ", " ").replace(" m", "").split())
    return kv


@pytest.fixture(scope="module")
def real(tmp_path_factory):
    d = str(tmp_path_factory.mktemp("report"))
    sim_rc, fw_rc, err = record.record(d, 7600 + os.getpid() % 200 * 3, root=ROOT, duration=3.0, bus=True)
    assert sim_rc == 0 and fw_rc == 0, err
    out = os.path.join(d, "out")
    r = run_report(d, out, "--scenario", SCEN)
    assert r.returncode == 0, r.stderr
    return d, out, r.stdout.strip().splitlines()[-1]


def test_signals_csv_has_the_columns_with_units_and_one_row_per_telemetry_tick(real):
    log, out, _ = real
    tel, _ = decode_log(log)
    with open(os.path.join(out, "signals.csv"), newline="") as f:
        rows = list(csv.reader(f))
    head = rows[0]
    for c in COLUMNS:
        assert c in head, c
    assert len(rows) - 1 == len(tel)
    i_t, i_d, i_q4 = head.index("t [s]"), head.index("d_min [m]"), head.index("q4 [rad]")
    k = len(tel) // 2
    assert float(rows[1 + k][i_t]) == tel[k].t
    assert float(rows[1 + k][i_q4]) == tel[k].q[3]
    d_csv = [float(r[i_d]) for r in rows[1:] if r[i_d] != ""]
    assert min(d_csv) == min(m.d_min for m in tel if math.isfinite(m.d_min))


def test_every_plot_is_a_readable_png(real):
    _, out, _ = real
    for name in PNGS:
        path = os.path.join(out, name)
        with open(path, "rb") as f:
            assert f.read(8) == b"\x89PNG\r\n\x1a\n", name
        img = mpimg.imread(path)
        assert img.shape[0] > 100 and img.shape[1] > 100, name
        assert img.std() > 0.01, f"{name} is blank"


def test_summary_numbers_equal_the_ones_computed_from_the_log(real):
    log, out, line = real
    tel, truth = decode_log(log)
    d_true = min(m.min_distance for m in truth if m.human_present and m.min_distance < 1e8)
    stops = hold_entries([m.mode for m in tel])
    kv = parse_line(line)
    assert int(kv["stops"]) == stops and stops >= 1
    assert kv["d_min_true"] == f"{d_true:.4f}"
    s_max = max(m.s for m in tel)
    assert kv["completed"] == ("yes" if s_max >= 1 - 1e-9 and tel[-1].mode in (1, 2) else "no")
    with open(os.path.join(out, "summary.json")) as f:
        s = json.load(f)
    assert s["d_min_true_m"] == d_true and s["stops"] == stops
    assert s["d_min_fw_m"] == min(m.d_min for m in tel if math.isfinite(m.d_min))
    assert s["kappa_max"] == max(m.kappa for m in tel)
    assert s["time_in_hold_s"] == pytest.approx(sum(m.mode == 3 for m in tel) * 0.001, abs=1e-9)


def test_report_page_tables_manifest_and_checksums(real):
    log, out, _ = real
    page = open(os.path.join(out, "report.html")).read()
    md = open(os.path.join(out, "report.md")).read()
    for name in PNGS:
        assert f"src='{name}'" in page and f"({name})" in md
    headings = " ".join(l for l in md.splitlines() if l.startswith("## "))
    for table in ("6.3,", "6.5,", "6.7,", "6.8)", "6.10)", "6.11,", "6.12)", "6.13)"):
        assert table in headings, table
    assert "<table>" in page and "Totals" in page
    man = json.load(open(os.path.join(out, "manifest.json")))
    fw = os.path.join(log, "fw.lcmlog")
    assert man["log"]["sha256"] == hashlib.sha256(open(fw, "rb").read()).hexdigest()
    assert man["records"]["fw"]["lost"] == 0 and man["records"]["fw"]["finished"] is True
    assert man["records"]["bus"]["kind"] == "bus"
    assert man["scenario_id"] == 4
    sums = dict(reversed(l.split("  ", 1)) for l in open(os.path.join(out, "SHA256SUMS")).read().splitlines())
    files = sorted(n for n in os.listdir(out) if n != "SHA256SUMS")
    assert sorted(sums) == files
    for n in files:
        assert sums[n] == hashlib.sha256(open(os.path.join(out, n), "rb").read()).hexdigest(), n


def synthetic_log(path, n=1000):
    """A known timeline: 1 ms ticks, HOLD on ticks 200-299 and 600-649 (then RECOVERY 20 ticks),
    LSPB s = min(1, k/800), ends in TRACK; SIM_TRUTH clearance 0.5 m with a 0.123 m dip at 450; one
    approach (d_min 0.3 m on ticks 150-349) holding the first stop; SSM k = 0.5 on ticks 100-399."""
    from hrc import lcmt_fw_telemetry, lcmt_sim_truth
    log = lcm.EventLog(path, "w", overwrite=True)
    for k in range(n):
        m = lcmt_fw_telemetry()
        m.utime, m.tick, m.t, m.period, m.scenario = 1000 * k, k, 0.001 * k, 0.001, 4
        m.mode = 3 if (200 <= k < 300 or 600 <= k < 650) else (4 if (300 <= k < 320 or 650 <= k < 670) else 1)
        m.s, m.sdot = min(1.0, k / 800.0), 0.0
        m.d_min = m.d_raw = 0.3 if 150 <= k < 350 else 0.5  # one approach inside r_caution (0.4 m)
        m.ssm_k = 0.5 if 100 <= k < 400 else 1.0
        m.kappa, m.sigma_min, m.gamma = 2.0, 0.3, 1.0
        m.p_W_tcp = [0.4 + 1e-4 * min(k, 800), -0.3, 1.2]
        log.write_event(1000 * k, "FW_TELEMETRY", m.encode())
        tr = lcmt_sim_truth()
        tr.utime, tr.step, tr.t = 1000 * k, k, 0.001 * k
        tr.human_present = 1
        tr.min_distance = 0.123 if k == 450 else 0.5
        log.write_event(1000 * k + 1, "SIM_TRUTH", tr.encode())
    log.close()


def test_completion_time_and_stops_follow_the_documented_rules_on_a_synthetic_log(tmp_path):
    log = str(tmp_path / "syn.lcmlog")
    synthetic_log(log)
    r = run_report(log, str(tmp_path / "out"))
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "completed=yes t=0.800 s stops=2 d_min_true=0.1230 m lost=bus:0"
    s = json.load(open(tmp_path / "out" / "summary.json"))
    assert s["stop_times_s"] == [0.2, 0.6] and s["release_times_s"] == [0.3, 0.65]
    assert s["time_in_hold_s"] == pytest.approx(0.150)
    assert s["approaches"] == 1 and s["stops_per_approach"] == [1]
    assert s["time_reduced_speed_s"] == pytest.approx(0.300) and s["ssm_k_min"] == 0.5


def test_a_bad_log_is_one_error_line_with_exit_2(tmp_path):
    bad = tmp_path / "bad.lcmlog"
    bad.write_bytes(b"not a log")
    r = run_report(str(bad), str(tmp_path / "out"))
    assert r.returncode == 2 and r.stderr.startswith("report: error:") and r.stderr.count("\n") == 1, r.stderr


def test_the_report_states_both_logs_completeness_first_and_the_summary_counts_them(real):
    from report import completeness
    d, out, line = real
    md = open(os.path.join(out, "report.md")).read().splitlines()
    assert md[2].startswith("Record complete: ") and "fw.lcmlog: complete" in md[2], md[:4]
    # the bus log (lcm-logger over UDP) may lose messages on a loaded machine: the report says so
    bus = completeness.check_bus(os.path.join(d, "run.lcmlog"))
    assert md[3].startswith("Record complete: " if bus.lost == 0 else "RECORD INCOMPLETE: ") and "run.lcmlog" in md[3]
    assert line.endswith(f" lost=fw:0,bus:{bus.lost}"), line


def test_an_incomplete_flight_record_is_stated_at_the_top_counted_in_the_summary_and_fails(real, tmp_path):
    d, _, _ = real
    data = open(os.path.join(d, "fw.lcmlog"), "rb").read()
    # take out whole events: everything from the 1000th PANDA_STATUS event up to the 1002nd
    import struct
    hdr = struct.Struct(">IqqII")
    offs, off, status = [], 0, []
    while off < len(data):
        _, _, _, cl, dl = hdr.unpack_from(data, off)
        ch = data[off + hdr.size: off + hdr.size + cl].decode()
        if ch == "PANDA_STATUS":
            status.append(off)
        off += hdr.size + cl + dl
    cut = tmp_path / "cut"
    cut.mkdir()
    (cut / "fw.lcmlog").write_bytes(data[:status[1000]] + data[status[1002]:])
    r = run_report(str(cut), str(tmp_path / "out"), "--scenario", SCEN)
    assert r.returncode == 3, r.stderr
    md = open(tmp_path / "out" / "report.md").read().splitlines()
    assert md[2].startswith("RECORD INCOMPLETE: ") and "events missing between utime" in md[2], md[:3]
    n = int(r.stdout.strip().rsplit("lost=fw:", 1)[1])
    assert n >= 8  # two ticks: status, verdict, command, telemetry each
    man = json.load(open(tmp_path / "out" / "manifest.json"))
    assert man["records"]["fw"]["lost"] == n

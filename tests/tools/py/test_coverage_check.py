"""assurance/coverage_check.py (make coverage's thresholds) on gcovr summaries made here: a module
below its threshold fails, safety and ctrl need every statement and 95 % of branches, an excluded
line needs a reason and a START its STOP, and the report lists every marker."""

import json
import os
import subprocess
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
CHECK = os.path.join(ROOT, "assurance", "coverage_check.py")


def summary(tmp_path, files):
    rows = [{"filename": f, "line_total": lt, "line_covered": lc, "branch_total": bt, "branch_covered": bc}
            for f, (lt, lc, bt, bc) in files.items()]
    p = tmp_path / "coverage.json"
    p.write_text(json.dumps({"files": rows}), encoding="utf-8")
    return str(p)


def run(tmp_path, files, sources=None):
    root = tmp_path / "root"
    for name, text in (sources or {}).items():
        q = root / name
        q.parent.mkdir(parents=True, exist_ok=True)
        q.write_text(text, encoding="utf-8")
    (root / "firmware").mkdir(parents=True, exist_ok=True)
    r = subprocess.run([sys.executable, CHECK, summary(tmp_path, files), "--out", str(tmp_path / "out"),
                        "--root", str(root)], capture_output=True, text=True)
    return r.returncode, r.stdout + r.stderr


GOOD = {"firmware/safety/a.c": (100, 100, 100, 96), "firmware/ctrl/b.c": (50, 50, 20, 20),
        "firmware/core/c.c": (100, 95, 10, 1)}


def test_thresholds_met_pass_with_the_closing_figure(tmp_path):
    rc, out = run(tmp_path, GOOD)
    assert rc == 0, out
    assert out.strip().splitlines()[-1].startswith("coverage: statements 98.00 % (245/250)")
    assert "thresholds met" in out


def test_one_missed_statement_in_safety_fails(tmp_path):
    rc, out = run(tmp_path, {**GOOD, "firmware/safety/a.c": (100, 99, 100, 100)})
    assert rc == 1 and "FAIL firmware/safety" in out


def test_branches_below_95_percent_in_ctrl_fail(tmp_path):
    rc, out = run(tmp_path, {**GOOD, "firmware/ctrl/b.c": (50, 50, 20, 18)})
    assert rc == 1 and "FAIL firmware/ctrl" in out


def test_another_module_below_95_percent_of_statements_fails(tmp_path):
    rc, out = run(tmp_path, {**GOOD, "firmware/core/c.c": (100, 94, 10, 10)})
    assert rc == 1 and "FAIL firmware/core" in out


def test_an_exclusion_without_a_reason_or_without_its_stop_fails_and_markers_are_listed(tmp_path):
    src = {"firmware/safety/a.c": "int f(void)\n{\n    return 0; /* GCOVR_EXCL_LINE */\n}\n"
                                  "/* GCOVR_EXCL_START: unreachable: range-checked by the caller */\n"}
    rc, out = run(tmp_path, GOOD, src)
    assert rc == 1
    assert "GCOVR_EXCL_LINE without a reason" in out and "GCOVR_EXCL_START without STOP" in out
    listed = (tmp_path / "out" / "exclusions.md").read_text(encoding="utf-8")
    assert "firmware/safety/a.c:5 | GCOVR_EXCL_START | unreachable: range-checked by the caller" in listed

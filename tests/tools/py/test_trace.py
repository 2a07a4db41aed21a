"""assurance/trace.py (make trace) on small trees made here: a requirement no test names, a tag
naming an unknown id, an empty tag and a doubly defined id each fail it; a fully traced tree
passes and its matrix names the test under the tag; and the repository itself is fully traced."""

import os
import subprocess
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
TRACE = os.path.join(ROOT, "assurance", "trace.py")

REQS = ("# R\n\n| id | source | statement |\n|---|---|---|\n"
        "| REQ-SUP-001 | §2.5.9 | no motion in the stop band |\n"
        "| REQ-BC-001 | IEC 61784-3 | every error class caught |\n")
C_TEST = ("/* verifies: REQ-SUP-001 */\nstatic void test_stop_band(void **state)\n{\n}\n")
PY_TEST = "# verifies: REQ-BC-001\ndef test_channel(tmp_path):\n    pass\n"


def tree(tmp_path, files):
    for name, text in files.items():
        p = tmp_path / name
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(text, encoding="utf-8")
    return str(tmp_path)


def run(root):
    r = subprocess.run([sys.executable, TRACE, "--root", root, "--out", os.path.join(root, "out")],
                       capture_output=True, text=True)
    return r.returncode, r.stdout + r.stderr


def test_a_fully_traced_tree_passes_and_the_matrix_names_each_test(tmp_path):
    root = tree(tmp_path, {"docs/requirements.md": REQS, "tests/safety/test_a.c": C_TEST,
                           "tests/tools/py/test_b.py": PY_TEST})
    rc, out = run(root)
    assert rc == 0, out
    assert "2 requirements, 2 traced to 2 tests, 0 untested, 0 unknown ids" in out
    matrix = open(os.path.join(root, "out", "matrix.md"), encoding="utf-8").read()
    assert "| REQ-SUP-001 | §2.5.9 | tests/safety/test_a.c::test_stop_band |" in matrix


def test_an_untested_requirement_fails(tmp_path):
    root = tree(tmp_path, {"docs/requirements.md": REQS, "tests/safety/test_a.c": C_TEST})
    rc, out = run(root)
    assert rc == 1 and "REQ-BC-001: no test verifies it" in out and "1 untested" in out


def test_a_tag_naming_an_unknown_id_fails(tmp_path):
    root = tree(tmp_path, {"docs/requirements.md": REQS, "tests/safety/test_a.c": C_TEST,
                           "tests/tools/py/test_b.py": PY_TEST.replace("REQ-BC-001", "REQ-BC-001 REQ-BC-009")})
    rc, out = run(root)
    assert rc == 1 and "REQ-BC-009 is not a requirement" in out and "1 unknown ids" in out


def test_an_empty_tag_and_a_doubly_defined_id_fail(tmp_path):
    root = tree(tmp_path, {"docs/requirements.md": REQS + "| REQ-BC-001 | x | again |\n",
                           "tests/safety/test_a.c": C_TEST + "/* verifies: the stop */\n",
                           "tests/tools/py/test_b.py": PY_TEST})
    rc, out = run(root)
    assert rc == 1 and "defined twice" in out and "names no REQ id" in out


def test_the_repository_is_fully_traced(tmp_path):
    rc, out = run_repo(tmp_path)
    assert rc == 0, out


def run_repo(tmp_path):
    r = subprocess.run([sys.executable, TRACE, "--root", ROOT, "--out", str(tmp_path)],
                       capture_output=True, text=True)
    return r.returncode, r.stdout + r.stderr

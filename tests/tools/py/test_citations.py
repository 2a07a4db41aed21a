"""scripts/check_citations.py and scripts/normalize_citations.py on small trees made here: an
unresolved DESIGN or thesis citation and a new legacy spelling fail the check, the rename
rewrites every legacy spelling (a thesis § after it stays the thesis') and is idempotent, and
the repository itself passes."""

import os
import shutil
import subprocess
import sys

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
CHECK = os.path.join(ROOT, "scripts", "check_citations.py")
NORMALIZE = os.path.join(ROOT, "scripts", "normalize_citations.py")

DESIGN = "# D\n\n## 3. The tick\n\n### 3.3 Overrun policy\n\n## 8. Safety\n\n## 12. Deviations\n\n### 12.4 No dwell\n"
REFERENCES = "# R\n\n| section | title | use |\n|---|---|---|\n| §2.6.3 | Ordering within a tick | x |\n| §4.1.3 | Capsule proxy set | y |\n"
README = "The design is docs/DESIGN.md.\n"


def tree(tmp_path, files, baseline=None):
    for name, text in {"docs/DESIGN.md": DESIGN, "docs/REFERENCES.md": REFERENCES, "README.md": README,
                       **files}.items():
        p = tmp_path / name
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(text, encoding="utf-8")
    if baseline is not None:
        (tmp_path / "scripts").mkdir(exist_ok=True)
        (tmp_path / "scripts" / "citations_legacy.txt").write_text(baseline, encoding="utf-8")
    return str(tmp_path)


def run(script, root, *args):
    r = subprocess.run([sys.executable, script, "--root", root, *args], capture_output=True, text=True)
    return r.returncode, r.stdout + r.stderr


def test_resolved_canonical_and_thesis_citations_pass(tmp_path):
    root = tree(tmp_path, {"firmware/a.c": "/* the tick (docs/DESIGN.md §3, §3.3 and §12.4; thesis §2.6.3) */\n"
                                           "/* docs/DESIGN.md\n * §8 \"Safety\", thesis §4.1.3 */\n"})
    rc, out = run(CHECK, root)
    assert rc == 0, out
    assert "check_citations: 6 passed, 0 failed" in out
    assert "4 canonical DESIGN" in out and "2 thesis" in out


@pytest.mark.parametrize("text, what", [
    ("/* docs/DESIGN.md §14 */\n", "docs/DESIGN.md has no §14"),
    ("/* docs/DESIGN.md §8, §4.1.3 */\n", "docs/DESIGN.md has no §4.1.3"),  # a thesis § needs a word
    ("/* thesis §9.9.9 */\n", "table has no §9.9.9"),
    ("/* DESIGN section 7 */\n", "docs/DESIGN.md has no §7"),
])
def test_an_unresolved_citation_fails_and_is_named(tmp_path, text, what):
    root = tree(tmp_path, {"hostsim/b.cpp": text}, baseline="hostsim/b.cpp 1\n")
    rc, out = run(CHECK, root)
    assert rc == 1
    assert "hostsim/b.cpp:1:" in out and what in out, out
    assert "1 failed" in out


def test_a_legacy_spelling_beyond_the_baseline_fails(tmp_path):
    text = "/* DESIGN section 8 */\n/* (DESIGN\n * section 3) */\n"
    root = tree(tmp_path, {"tools/c.c": text}, baseline="tools/c.c 2\n")
    assert run(CHECK, root)[0] == 0
    root = tree(tmp_path, {"tools/c.c": text + "/* DESIGN 12.4 */\n"})
    rc, out = run(CHECK, root)
    assert rc == 1 and "tools/c.c:1: 3 legacy DESIGN citation(s)" in out and "2 allowed" in out, out
    root = tree(tmp_path, {"tools/new.c": "/* DESIGN 3 */\n"})
    rc, out = run(CHECK, root)
    assert rc == 1 and "tools/new.c:1: 1 legacy" in out and "0 allowed" in out
    # after merging a branch written before the rename: today's counts become the baseline
    rc, out = run(CHECK, root, "--update-baseline")
    assert rc == 0 and "tools/new.c 1" in (tmp_path / "scripts/citations_legacy.txt").read_text(), out


def test_the_rename_rewrites_every_spelling_and_is_idempotent(tmp_path):
    text = ("/* (DESIGN section 8, §4.1.3) */\n"
            "/* DESIGN sections 3 \"Determinism\" and 12.4; thesis §2.6.3 */\n"
            "/* budget (DESIGN\n * section 3) */\n"
            "# DESIGN.md section 8, DESIGN 12.4, DESIGN defaults\n")
    want = ("/* (docs/DESIGN.md §8, thesis §4.1.3) */\n"
            "/* docs/DESIGN.md §3 \"Determinism\" and §12.4; thesis §2.6.3 */\n"
            "/* budget (docs/DESIGN.md\n * §3) */\n"
            "# docs/DESIGN.md §8, docs/DESIGN.md §12.4, DESIGN defaults\n")
    root = tree(tmp_path, {"firmware/d.c": text}, baseline="firmware/d.c 5\n")
    assert run(CHECK, root)[0] == 0
    rc, out = run(NORMALIZE, root, "--check")
    assert rc == 1 and "firmware/d.c: 5 citation(s)" in out
    assert (tmp_path / "firmware/d.c").read_text() == text  # --check changes nothing
    rc, out = run(NORMALIZE, root)
    assert rc == 0
    assert (tmp_path / "firmware/d.c").read_text() == want
    assert "firmware/d.c" not in (tmp_path / "scripts/citations_legacy.txt").read_text()
    rc, out = run(NORMALIZE, root)
    assert "0 citation(s) in 0 file(s)" in out and (tmp_path / "firmware/d.c").read_text() == want
    rc, out = run(CHECK, root)
    assert rc == 0 and "0 legacy DESIGN" in out, out


def test_the_rename_of_a_folder_leaves_the_others(tmp_path):
    root = tree(tmp_path, {"hostsim/e.h": "// DESIGN section 8\n", "firmware/f.h": "/* DESIGN section 8 */\n"},
                baseline="hostsim/e.h 1\nfirmware/f.h 1\n")
    run(NORMALIZE, root, "hostsim")
    assert (tmp_path / "hostsim/e.h").read_text() == "// docs/DESIGN.md §8\n"
    assert (tmp_path / "firmware/f.h").read_text() == "/* DESIGN section 8 */\n"
    assert "firmware/f.h 1" in (tmp_path / "scripts/citations_legacy.txt").read_text()


def test_a_readme_pointing_outside_fails(tmp_path):
    root = tree(tmp_path, {"README.md": "The brief is ../shared/DESIGN.md.\n"})
    rc, out = run(CHECK, root)
    assert rc == 1 and "README.md: points outside the repository" in out


def test_the_repository_passes():
    rc, out = run(CHECK, ROOT)
    assert rc == 0, out

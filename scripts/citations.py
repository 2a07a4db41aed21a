"""Citations in the tree: of docs/DESIGN.md (by section) and of the thesis (by section number).

Used by scripts/check_citations.py (does every citation resolve?) and
scripts/normalize_citations.py (rewrite the legacy spellings into the canonical one).

Spellings:
  canonical   docs/DESIGN.md §8            a DESIGN section; a run of them after one path:
              docs/DESIGN.md §3, §8 and §13   docs/DESIGN.md §3 "Determinism", §13 "The record"
  legacy      DESIGN section 8, DESIGN sections 7 and 9, DESIGN 12.4, DESIGN.md section 8,
              DESIGN.md §8 (no "docs/"): the same sections, in the spellings of before docs/
  thesis      §4.1.3, thesis §2.6.3: any § not in a DESIGN run is a section of the thesis
A comment may break a citation across lines ("DESIGN\\n * section 4"). In a canonical run every
§ is a DESIGN section, so a thesis section right after one needs a word in between
("docs/DESIGN.md §8, thesis §4.1.3"); a legacy run holds bare numbers only, and a § after it is
the thesis'.
"""

import os
import re
import subprocess
from dataclasses import dataclass, field

# What is scanned: source, build and documentation files below these paths.
SCAN_PATHS = ("firmware", "tools", "hostsim", "tests", "lcmtypes", "bench", "scripts", "data/scenarios",
              "mk", "docs", "Makefile", "README.md")
SUFFIXES = (".c", ".h", ".cpp", ".hpp", ".py", ".lcm", ".sh", ".mk", ".ini", ".md", ".txt")
# These files spell citations as examples (the scripts and their test).
SKIP = {"scripts/citations.py", "scripts/check_citations.py", "scripts/normalize_citations.py",
        "scripts/citations_legacy.txt", "tests/tools/py/test_citations.py"}
DESIGN_DOC = "docs/DESIGN.md"
REFERENCES_DOC = "docs/REFERENCES.md"
LEGACY_BASELINE = "scripts/citations_legacy.txt"

NUM = r"\d+(?:\.\d+)*"
SEP = re.compile(r"(?:\s|//|/\*|\*/|\*(?!\d)|#)*")  # blanks and comment leaders, across lines
SECT = re.compile(r"§(" + NUM + r")(?![\d])")
CONNECTOR = re.compile(r"(?:,|and\b|&)")
QUOTED = re.compile(r"\"[^\"\n]{1,60}\"")
CANONICAL = re.compile(r"docs/DESIGN\.md")
LEGACY = re.compile(r"(?<![\w/.])DESIGN(?:\.md)?(?![\w])")
SECTION_WORD = re.compile(r"sections?\b")
BARE = re.compile(r"(" + NUM + r")(?!\w)(?!\.\d)")


@dataclass
class Citation:
    kind: str          # "design" (canonical), "legacy" or "thesis"
    refs: list         # section numbers as strings ("8", "12.4", "4.1.3")
    start: int         # offset of the citation in the text
    end: int           # offset just after it
    line: int = 0      # 1-based line of start
    text: str = ""     # the citation as written (blanks squeezed)
    spans: list = field(default_factory=list)  # (start, end) of each number, for rewriting


def _skip(text, pos):
    return SEP.match(text, pos).end()


def _canonical_run(text, pos):
    """After `docs/DESIGN.md`: the § refs of the run, their spans and its end (no ref: None)."""
    refs, spans, end, expect_ref = [], [], pos, True
    while True:
        p = _skip(text, end)
        if expect_ref:
            m = SECT.match(text, p)
            if not m:
                return None
            refs.append(m.group(1))
            spans.append((m.start(1), m.end(1)))
            end, expect_ref = m.end(), False
            continue
        q = QUOTED.match(text, p)
        if q:
            end = q.end()
            continue
        c = CONNECTOR.match(text, p)
        if c and SECT.match(text, _skip(text, c.end())):
            end, expect_ref = c.end(), True
            continue
        return refs, spans, end


def _legacy_run(text, pos):
    """After a legacy DESIGN anchor: bare section numbers (the words "section(s)" allowed)."""
    refs, spans, words, end = [], [], [], pos
    need = True  # a number must come next
    while True:
        p = _skip(text, end)
        w = SECTION_WORD.match(text, p)
        if w and need:
            words.append((p, _skip(text, w.end())))
            p = _skip(text, w.end())
        m = (SECT.match(text, p) if not refs else None) or BARE.match(text, p)
        if m and need:
            g = 1
            refs.append(m.group(g))
            spans.append((m.start(g), m.end(g)))
            end, need = m.end(), False
            continue
        if not refs:
            return None
        q = QUOTED.match(text, p)
        if q:
            end = q.end()
            continue
        c = CONNECTOR.match(text, p)
        if c:
            nxt = _skip(text, c.end())
            w2 = SECTION_WORD.match(text, nxt)
            nxt2 = _skip(text, w2.end()) if w2 else nxt
            if BARE.match(text, nxt2) and not text.startswith("§", nxt2):
                end, need = c.end(), True
                continue
        return refs, spans, end, words


def line_of(text, offset):
    return text.count("\n", 0, offset) + 1


def find(text):
    """Every citation in `text`, in order."""
    found, taken = [], []
    for m in CANONICAL.finditer(text):
        run = _canonical_run(text, m.end())
        if run:
            refs, spans, end = run
            found.append(Citation("design", refs, m.start(), end, spans=spans))
            taken.append((m.start(), end))
    for m in LEGACY.finditer(text):
        if any(a <= m.start() < b for a, b in taken):
            continue
        run = _legacy_run(text, m.end())
        if run:
            refs, spans, end, words = run
            c = Citation("legacy", refs, m.start(), end, spans=spans)
            c.words = words
            found.append(c)
            taken.append((m.start(), end))
    for m in SECT.finditer(text):
        if any(a <= m.start() < b for a, b in taken):
            continue
        found.append(Citation("thesis", [m.group(1)], m.start(), m.end(), spans=[(m.start(1), m.end(1))]))
    for c in found:
        c.line = line_of(text, c.start)
        c.text = " ".join(text[c.start:c.end].split())
    found.sort(key=lambda c: c.start)
    return found


def _numbers(root, doc, pattern):
    """The section numbers matched by `pattern` (group 1) at the start of doc's lines."""
    with open(os.path.join(root, doc), encoding="utf-8") as f:
        return [m.group(1) for m in (re.match(pattern, line) for line in f) if m]


def design_headings(root):
    """Section numbers of docs/DESIGN.md's headings: "## 3. The tick" -> "3", "### 3.2 ..." -> "3.2"."""
    return _numbers(root, DESIGN_DOC, r"^#{2,4}\s+(" + NUM + r")\.?\s+\S")


def reference_rows(root):
    """Thesis sections with a row in docs/REFERENCES.md ("| §4.1.3 | ... |")."""
    return _numbers(root, REFERENCES_DOC, r"^\|\s*§(" + NUM + r")\s*\|")


def files(root):
    """The files scanned, relative to root: git's tracked and untracked-not-ignored files when
    root is a checkout, else every file below the scan paths."""
    try:
        out = subprocess.run(["git", "-C", root, "ls-files", "--cached", "--others", "--exclude-standard", "--",
                              *SCAN_PATHS], check=True, capture_output=True, text=True).stdout.split("\n")
        names = sorted({n for n in out if n})
    except (OSError, subprocess.CalledProcessError):
        names = []
        for p in SCAN_PATHS:
            full = os.path.join(root, p)
            if os.path.isfile(full):
                names.append(p)
            for d, _, fs in os.walk(full):
                names += [os.path.relpath(os.path.join(d, f), root) for f in fs]
        names = sorted(set(names))
    keep = []
    for n in names:
        base = os.path.basename(n)
        if n in SKIP or not os.path.isfile(os.path.join(root, n)):
            continue
        if n.endswith(SUFFIXES) or base == "Makefile":
            keep.append(n)
    return keep


def read(root, name):
    with open(os.path.join(root, name), encoding="utf-8", errors="replace") as f:
        return f.read()


def load_baseline(root):
    """Legacy spellings allowed per file until the rename ("path count" lines, # comments)."""
    allowed = {}
    path = os.path.join(root, LEGACY_BASELINE)
    if os.path.exists(path):
        with open(path, encoding="utf-8") as f:
            for line in f:
                line = line.split("#", 1)[0].split()
                if len(line) == 2:
                    allowed[line[0]] = int(line[1])
    return allowed


def write_baseline(root, counts):
    lines = ["# scripts/citations_legacy.txt - legacy DESIGN citation spellings allowed per file (path count).",
             "# A file may only go down; scripts/normalize_citations.py rewrites them and this list.",
             "# scripts/check_citations.py fails on a file above its count or not listed with any."]
    lines += [f"{name} {n}" for name, n in sorted(counts.items()) if n > 0]
    with open(os.path.join(root, LEGACY_BASELINE), "w", encoding="utf-8") as f:
        f.write("\n".join(lines) + "\n")


def canonicalize(text):
    """The text with every legacy citation rewritten to the canonical spelling; returns
    (new_text, number_rewritten). Idempotent: canonical citations are left as they are."""
    edits = []  # (start, end, replacement)
    count = 0
    for c in find(text):
        if c.kind != "legacy":
            continue
        count += 1
        m = LEGACY.match(text, c.start)
        edits.append((m.start(), m.end(), "docs/DESIGN.md"))
        for a, b in c.words:
            edits.append((a, b, ""))
        for a, b in c.spans:
            if not text.startswith("§", a - 1):
                edits.append((a, a, "§"))
        # a thesis § right after the run (", §4.1.3"): say so, or it would read as a DESIGN one
        p = _skip(text, c.end)
        cm = CONNECTOR.match(text, p)
        q = _skip(text, cm.end()) if cm and cm.group(0) == "," else p
        if text.startswith("§", q):
            edits.append((q, q, "thesis "))
    out, last = [], 0
    for a, b, r in sorted(edits, key=lambda e: (e[0], e[1])):
        out.append(text[last:a])
        out.append(r)
        last = max(last, b)
    out.append(text[last:])
    return "".join(out), count

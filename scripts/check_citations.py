#!/usr/bin/env python3
"""scripts/check_citations.py [--root DIR] [--list] [--update-baseline] - do the tree's citations resolve?

Every DESIGN citation (canonical `docs/DESIGN.md §8`, or a legacy spelling such as `DESIGN
section 8` / `DESIGN 12.4`) must name a heading of docs/DESIGN.md, and every thesis section
`§x.y` a row of docs/REFERENCES.md. New code writes the canonical spelling: a file may hold no
more legacy spellings than scripts/citations_legacy.txt allows it (the count left until
scripts/normalize_citations.py rewrites them). Prints what does not hold, then one line
"N passed, N failed" over the checks (scripts/run_tests.sh's protocol); exits 1 on a failure.
"""
import argparse
import collections
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import citations  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--root", default=os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    ap.add_argument("--list", action="store_true", help="print every citation found")
    ap.add_argument("--update-baseline", action="store_true",
                    help="write today's legacy counts into scripts/citations_legacy.txt (after merging "
                         "branches written before the rename), then check")
    a = ap.parse_args()
    root = a.root
    checks = []  # (name, problems)

    # The documents themselves: numbered headings, each number once; thesis rows once.
    heads = citations.design_headings(root)
    dup = [h for h, n in collections.Counter(heads).items() if n > 1]
    top = [h for h in heads if "." not in h]
    problems = [f"{citations.DESIGN_DOC}: heading {h} appears more than once" for h in dup]
    if top != sorted(top, key=int):
        problems.append(f"{citations.DESIGN_DOC}: sections out of order: {' '.join(top)}")
    rows = citations.reference_rows(root)
    problems += [f"{citations.REFERENCES_DOC}: §{r} has more than one row"
                 for r, n in collections.Counter(rows).items() if n > 1]
    checks.append(("the documents are numbered once", problems))

    heads, rows = set(heads), set(rows)
    found = collections.defaultdict(list)
    for name in citations.files(root):
        for c in citations.find(citations.read(root, name)):
            if c.kind == "thesis" and name == citations.REFERENCES_DOC:
                continue  # its table's own first column
            found[c.kind].append((name, c))
            if a.list:
                print(f"{name}:{c.line}: {c.kind}: {c.text}")

    def unresolved(kind, known, what):
        out = []
        for name, c in found[kind]:
            for r in c.refs:
                if r not in known:
                    out.append(f"{name}:{c.line}: {c.text}: {what} has no §{r}")
        return out

    checks.append(("canonical DESIGN citations resolve",
                   unresolved("design", heads, f"{citations.DESIGN_DOC}")))
    checks.append(("legacy DESIGN citations resolve", unresolved("legacy", heads, f"{citations.DESIGN_DOC}")))
    checks.append(("thesis citations have a row in docs/REFERENCES.md",
                   unresolved("thesis", rows, f"{citations.REFERENCES_DOC}'s table")))

    legacy = collections.Counter(name for name, _ in found["legacy"])
    if a.update_baseline:
        citations.write_baseline(root, legacy)
    allowed = citations.load_baseline(root)
    problems = []
    for name, n in sorted(legacy.items()):
        if n > allowed.get(name, 0):
            first = next(c for f, c in found["legacy"] if f == name)
            problems.append(f"{name}:{first.line}: {n} legacy DESIGN citation(s) (\"{first.text}\"), "
                            f"{allowed.get(name, 0)} allowed: write docs/DESIGN.md §N")
    checks.append(("no new legacy spellings", problems))

    readme = os.path.join(root, "README.md")
    problems = []
    if os.path.exists(readme):
        with open(readme, encoding="utf-8") as f:
            text = f.read()
        if "../shared/" in text:
            problems.append("README.md: points outside the repository (../shared/): the design is docs/DESIGN.md")
        if "docs/DESIGN.md" not in text:
            problems.append("README.md: does not point to docs/DESIGN.md")
    checks.append(("README points to docs/", problems))

    failed = 0
    for name, problems in checks:
        for p in problems:
            print(p)
        print(f"{'ok  ' if not problems else 'FAIL'} {name}" + (f" ({len(problems)})" if problems else ""))
        failed += bool(problems)
    n_design = sum(len(c.refs) for _, c in found["design"])
    n_legacy = sum(len(c.refs) for _, c in found["legacy"])
    thesis = {r for _, c in found["thesis"] for r in c.refs}
    print(f"citations: {n_design} canonical DESIGN, {n_legacy} legacy DESIGN in {len(legacy)} files "
          f"(scripts/normalize_citations.py rewrites them), {len(found['thesis'])} thesis "
          f"({len(thesis)} sections)")
    print(f"check_citations: {len(checks) - failed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())

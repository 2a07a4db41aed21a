#!/usr/bin/env python3
"""assurance/coverage_check.py - thresholds, per-file table and the exclusion list of make coverage.

    coverage_check.py COVERAGE_JSON --out DIR [--root .]

COVERAGE_JSON is gcovr's --json-summary. Writes DIR/coverage.txt (statements and branches per file
and per module) and DIR/exclusions.md (every GCOVR_EXCL marker under firmware/ with its reason),
prints the table's module lines and one closing figure, and exits 1 when:
  - a module misses its threshold (firmware/safety, firmware/ctrl: 100 % of statements and
    >= 95 % of branches; every other module: >= 95 % of statements), or
  - a GCOVR_EXCL marker has no reason in its own comment ("GCOVR_EXCL_LINE: why"), or a
    GCOVR_EXCL_START has no matching GCOVR_EXCL_STOP.
"""
import argparse
import json
import os
import re
import sys

STRICT = {"firmware/safety", "firmware/ctrl"}
STMT_STRICT, BRANCH_STRICT, STMT_OTHER = 100.0, 95.0, 95.0
MARKER = re.compile(r"GCOVR_EXCL_(LINE|START|STOP|BR_LINE)\b[:\s]*(.*)")


def module_of(path):
    parts = path.split("/")
    return "/".join(parts[:3]) if parts[:3] == ["firmware", "port", "host"] else "/".join(parts[:2])


def pct(c, t):
    return 100.0 * c / t if t else 100.0


def markers(root):
    """Every GCOVR_EXCL marker in firmware/ as (file, line, kind, reason)."""
    found = []
    for d, _, files in os.walk(os.path.join(root, "firmware")):
        for name in sorted(files):
            if not name.endswith((".c", ".h")):
                continue
            path = os.path.join(d, name)
            rel = os.path.relpath(path, root)
            with open(path, encoding="utf-8") as fh:
                for no, text in enumerate(fh, 1):
                    m = MARKER.search(text)
                    if m:
                        reason = m.group(2).split("*/")[0].strip()
                        found.append((rel, no, m.group(1), reason))
    return sorted(found)


def excluded_lines(found):
    """Lines excluded per file: a LINE marker is one line, START..STOP the lines between."""
    count, open_at, errors = 0, {}, []
    for rel, no, kind, reason in found:
        if kind in ("LINE", "BR_LINE"):
            count += 1 if kind == "LINE" else 0
        elif kind == "START":
            if rel in open_at:
                errors.append(f"{rel}:{no}: GCOVR_EXCL_START inside another region")
            open_at[rel] = no
        elif kind == "STOP":
            if rel not in open_at:
                errors.append(f"{rel}:{no}: GCOVR_EXCL_STOP without START")
            else:
                count += no - open_at.pop(rel) - 1
        if kind != "STOP" and len(reason) < 8:
            errors.append(f"{rel}:{no}: GCOVR_EXCL_{kind} without a reason in its comment")
    errors += [f"{rel}:{no}: GCOVR_EXCL_START without STOP" for rel, no in open_at.items()]
    return count, errors


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("summary")
    ap.add_argument("--out", required=True)
    ap.add_argument("--root", default=".")
    args = ap.parse_args()
    with open(args.summary, encoding="utf-8") as fh:
        data = json.load(fh)
    files = sorted(data["files"], key=lambda f: f["filename"])
    mods = {}
    rows = ["file                                          stmts  covered   stmt%  branches covered  branch%"]
    for f in files:
        name = f["filename"]
        m = mods.setdefault(module_of(name), [0, 0, 0, 0])
        lc, lt = f["line_covered"], f["line_total"]
        bc, bt = f["branch_covered"], f["branch_total"]
        m[0] += lc; m[1] += lt; m[2] += bc; m[3] += bt
        rows.append(f"{name:45s} {lt:6d} {lc:8d} {pct(lc, lt):7.2f} {bt:9d} {bc:7d} {pct(bc, bt):8.2f}")
    rows.append("")
    rows.append("module                                        stmts  covered   stmt%  branches covered  branch%  threshold")
    failures = []
    for mod in sorted(mods):
        lc, lt, bc, bt = mods[mod]
        sp, bp = pct(lc, lt), pct(bc, bt)
        strict = mod in STRICT
        need = f"stmt 100 %, branch >= {BRANCH_STRICT:.0f} %" if strict else f"stmt >= {STMT_OTHER:.0f} %"
        ok = (lc == lt and bp >= BRANCH_STRICT) if strict else (sp >= STMT_OTHER)
        if not ok:
            failures.append(f"{mod}: statements {sp:.2f} %, branches {bp:.2f} % (needs {need})")
        rows.append(f"{mod:45s} {lt:6d} {lc:8d} {sp:7.2f} {bt:9d} {bc:7d} {bp:8.2f}  {need}: "
                    f"{'met' if ok else 'MISSED'}")
    found = markers(args.root)
    n_excl, marker_errors = excluded_lines(found)
    failures += marker_errors
    tl = sum(m[1] for m in mods.values()); tc = sum(m[0] for m in mods.values())
    tbt = sum(m[3] for m in mods.values()); tbc = sum(m[2] for m in mods.values())
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "coverage.txt"), "w", encoding="utf-8") as fh:
        fh.write("\n".join(rows) + "\n")
    with open(os.path.join(args.out, "exclusions.md"), "w", encoding="utf-8") as fh:
        fh.write("# Lines excluded from coverage (GCOVR_EXCL markers in firmware/)\n\n")
        fh.write(f"{len(found)} markers, {n_excl} excluded lines.\n\n| file:line | marker | reason |\n|---|---|---|\n")
        for rel, no, kind, reason in found:
            shown = "(end of the region above)" if kind == "STOP" else (reason or "(none)")
            fh.write(f"| {rel}:{no} | GCOVR_EXCL_{kind} | {shown} |\n")
    print("\n".join(r for r in rows if not r.startswith("firmware/") or "threshold" in r or ": " in r))
    print(f"exclusions ({len(found)} markers, {n_excl} lines): {os.path.join(args.out, 'exclusions.md')}")
    for f in failures:
        print("coverage: FAIL " + f)
    verdict = "thresholds met" if not failures else f"{len(failures)} failure(s)"
    print(f"coverage: statements {pct(tc, tl):.2f} % ({tc}/{tl}), branches {pct(tbc, tbt):.2f} % "
          f"({tbc}/{tbt}); safety {pct(mods.get('firmware/safety', [0,0])[0], mods.get('firmware/safety', [0,0])[1]):.2f} % "
          f"stmt; ctrl {pct(mods.get('firmware/ctrl', [0,0])[0], mods.get('firmware/ctrl', [0,0])[1]):.2f} % stmt; "
          f"{n_excl} lines excluded; {verdict}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

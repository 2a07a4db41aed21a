#!/usr/bin/env python3
"""scripts/misra_check.py FINDINGS [DEVIATIONS_MD] - cross-check cppcheck's MISRA C:2012 findings
against the deviation records (docs/misra/deviations.md). Called by scripts/lint.sh.

FINDINGS is cppcheck's stderr with --addon=misra ("file:line:col: style: ... [misra-c2012-R]"
followed by the source line). Each record of the deviations file is one row of its table

    | D1 | 15.5 | firmware/** | <regex> | <ids> |

rules (space separated), a file glob (fnmatch, ** allowed), a Python regex the flagged source text must match (the
text from the flagged column to the end of the line; the whole line for column 0; an empty cell
matches anything) and, optionally, identifiers (space separated) of which one must appear on the
flagged line or the 12 lines after it and each of which must be used outside the analysed cores
(tests/, tools/, bench/, hostsim/, firmware/port/). A finding is covered when some record of its
rule matches it. Exit 1 when a finding is not covered, or a record covers no finding (stale: a
deviation that no longer applies must go); prints the count per record and per rule.
"""
import fnmatch
import os
import re
import subprocess
import sys
from collections import Counter, defaultdict

FINDING = re.compile(r"^(\S+?):(\d+):(\d+): .*\[misra-c2012-([0-9.]+)\]")
OUTSIDE = ["tests", "tools", "bench", "hostsim", "firmware/port"]


def load_records(path):
    recs = []
    for line in open(path, encoding="utf-8"):
        if not line.startswith("| D"):
            continue
        # cells split at unescaped |; a \| inside a cell is the regex's alternation
        cells = [c.strip().replace("\\|", "|") for c in re.split(r"(?<!\\)\|", line.strip()[1:-1])]
        if not cells or len(cells) < 4:
            continue
        rid, rule, glob, rx = cells[:4]
        ids = cells[4].split() if len(cells) > 4 else []
        rx = rx.strip("`")
        recs.append({"id": rid, "rules": rule.split(), "glob": glob.strip("`"), "rx": re.compile(rx) if rx else None,
                     "ids": [i.strip("`") for i in ids], "n": 0})
    return recs


def used_outside(ident):
    r = subprocess.run(["grep", "-rlw", "--include=*.c", "--include=*.h", "--include=*.cpp", "--include=*.py",
                        ident] + [d for d in OUTSIDE if os.path.isdir(d)], capture_output=True, text=True)
    return r.stdout.strip() != ""


def main():
    if len(sys.argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    recs = load_records(sys.argv[2] if len(sys.argv) > 2 else "docs/misra/deviations.md")
    if not recs:
        print("misra: no deviation records found", file=sys.stderr)
        return 2
    bad_ids = [(r["id"], i) for r in recs for i in r["ids"] if not used_outside(i)]
    for rid, i in bad_ids:
        print(f"misra: record {rid}: {i} is not used outside the analysed cores: the record does not apply")
    cache = {}
    uncovered, per_rule = [], Counter()
    for line in open(sys.argv[1], encoding="utf-8", errors="replace"):
        m = FINDING.match(line)
        if not m:
            continue
        f, ln, col, rule = m.group(1), int(m.group(2)), int(m.group(3)), m.group(4)
        per_rule[rule] += 1
        if f not in cache:
            cache[f] = open(f, encoding="utf-8", errors="replace").read().split("\n")
        src = cache[f][ln - 1] if ln - 1 < len(cache[f]) else ""
        text = src[col - 1:] if col > 0 else src
        window = "\n".join(cache[f][ln - 1:ln + 12])
        for r in recs:
            if rule not in r["rules"] or not fnmatch.fnmatch(f, r["glob"]):
                continue
            if r["rx"] is not None and not r["rx"].search(text):
                continue
            if r["ids"] and not any(re.search(r"\b" + re.escape(i) + r"\b", window) for i in r["ids"]):
                continue
            r["n"] += 1
            break
        else:
            uncovered.append(f"{f}:{ln}:{col}: misra-c2012-{rule}: {src.strip()}")
    by_rule = defaultdict(int)
    for r in recs:
        for rule in r["rules"]:
            by_rule[rule] += 1
        print(f"misra: {r['id']} (rule {' '.join(r['rules'])}, {r['glob']}): covers {r['n']} findings")
    stale = [r["id"] for r in recs if r["n"] == 0]
    total = sum(per_rule.values())
    print(f"misra: {total} findings, {total - len(uncovered)} covered by {len(recs)} deviation records "
          f"(records per rule: {', '.join(f'{k}: {v}' for k, v in sorted(by_rule.items(), key=lambda kv: [int(x) for x in kv[0].split('.')]))})")
    for u in uncovered:
        print(f"misra: NOT COVERED {u}")
    for s in stale:
        print(f"misra: record {s} covers nothing: remove it")
    return 1 if (uncovered or stale or bad_ids) else 0


if __name__ == "__main__":
    sys.exit(main())

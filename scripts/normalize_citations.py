#!/usr/bin/env python3
"""scripts/normalize_citations.py [--root DIR] [--check] [PATH...] - rewrite the legacy DESIGN
citations into the canonical spelling, in place.

  DESIGN section 8           -> docs/DESIGN.md §8
  DESIGN sections 3, 8 and 9 -> docs/DESIGN.md §3, §8 and §9
  DESIGN 12.4, DESIGN.md §8  -> docs/DESIGN.md §12.4, docs/DESIGN.md §8
  DESIGN section 8, §4.1.3   -> docs/DESIGN.md §8, thesis §4.1.3   (the thesis' § stays the thesis')
Only the citation's words change (line breaks and comment leaders inside it are kept). Without
PATH, every file scripts/check_citations.py scans; a PATH may be a folder. Idempotent: a second
run changes nothing. Afterwards scripts/citations_legacy.txt holds the counts that are left.
--check: change nothing, list what would change, exit 1 if anything would.
"""
import argparse
import collections
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import citations  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--root", default=os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    ap.add_argument("--check", action="store_true")
    ap.add_argument("paths", nargs="*")
    a = ap.parse_args()
    root = a.root
    wanted = [os.path.normpath(p).rstrip("/") for p in a.paths]
    every = citations.files(root)
    chosen = [n for n in every if not wanted or any(n == w or n.startswith(w + "/") for w in wanted)]
    total, changed = 0, []
    for name in chosen:
        text = citations.read(root, name)
        new, n = citations.canonicalize(text)
        if n and new != text:
            total += n
            changed.append(name)
            print(f"{name}: {n} citation(s)")
            if not a.check:
                with open(os.path.join(root, name), "w", encoding="utf-8") as f:
                    f.write(new)
    if not a.check:
        left = collections.Counter()
        for name in every:
            left[name] = sum(c.kind == "legacy" for c in citations.find(citations.read(root, name)))
        allowed = citations.load_baseline(root)
        if allowed or any(left.values()):
            citations.write_baseline(root, {n: min(left[n], allowed.get(n, left[n])) for n in left})
    print(f"normalize_citations: {total} citation(s) in {len(changed)} file(s)" +
          (" would change" if a.check else " rewritten"))
    return 1 if (a.check and changed) else 0


if __name__ == "__main__":
    sys.exit(main())

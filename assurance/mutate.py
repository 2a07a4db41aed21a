#!/usr/bin/env python3
"""assurance/mutate.py - mutation testing of firmware/safety and firmware/ctrl (make mutate).

    mutate.py --out DIR [--sample N] [--seed S] [--files F...] [--venv DIR] [--jobs J]

For each source file, universalmutator (pinned in tools/requirements.txt) writes every mutant it
knows for C; they are drawn in a seeded order until N per file (N = 0: all) have been run
against the tests, each judged:
  stillborn   the mutant does not compile with the firmware's strict warning set (not counted)
  equivalent  its object code (-g0) is byte-identical to the original's: trivially equivalent
              (compiler equivalence), not counted
  killed      a test of the narrow build fails, crashes or exceeds its time limit (3 x the
              original's time + 10 s)
  survived    every test passes: the tests do not see the change
The narrow build: every firmware module compiled once (the host double build's flags), the
mutated file compiled on its own and linked ahead of the archive into the test binaries of
tests/safety and tests/ctrl only (a safety mutant runs the safety suites first, then ctrl's; a
ctrl mutant only ctrl's), stopping at the first failing suite.
Writes DIR/mutants.md (per file: killed / survived / equivalent / stillborn, the score
killed / (killed + survived), and every survivor with its diff) and DIR/results.json; prints one
line per file and ends with
    mutate: N mutants run in F files: K killed, S survived (score P %); E equivalent, B stillborn
Exit 0 (survivors are reported, not failed: they need a test or a reason, docs/mutation.md).
"""
import argparse
import glob
import hashlib
import json
import os
import random
import shutil
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MODULES = ["core", "kin", "ik", "traj", "safety", "ctrl", "sim"]
INC = ["-I" + os.path.join(ROOT, "firmware", m) for m in MODULES]
FW_WARN = ("-Wall -Wextra -Werror -Wconversion -Wsign-conversion -Wshadow -Wdouble-promotion -pedantic "
           "-Wstrict-prototypes -Wmissing-prototypes -Wvla -Wcast-qual -Wundef -Wswitch-enum").split()
FW_CFLAGS = ["-std=c11", "-O2"] + FW_WARN + ["-ffp-contract=off", "-fno-math-errno", "-fno-common"] + INC
TEST_CFLAGS = ["-std=c11", "-O2", "-Wall", "-Wextra", "-Werror", "-Wno-unused-function",
               "-ffp-contract=off"] + INC + ["-I" + os.path.join(ROOT, "firmware", "port", "host"),
                                             "-I" + os.path.join(ROOT, "tests", "support")]
TEST_LIBS = ["-lcjson", "-lcmocka", "-lm"]
CC = os.environ.get("CC", "cc")
DEFAULT_FILES = sorted(glob.glob(os.path.join(ROOT, "firmware", "safety", "*.c")) +
                       glob.glob(os.path.join(ROOT, "firmware", "ctrl", "*.c")))


def sh(cmd, **kw):
    return subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, **kw)


def compile_obj(src, obj, extra=()):
    r = sh([CC] + FW_CFLAGS + list(extra) + ["-c", src, "-o", obj])
    return r.returncode == 0, r.stdout


class Bench:
    """The narrow build: libfw.a, the support objects and the safety/ctrl test objects."""

    def __init__(self, work):
        self.work = work
        os.makedirs(work, exist_ok=True)
        self.objs = {}
        for m in MODULES:
            for src in sorted(glob.glob(os.path.join(ROOT, "firmware", m, "*.c"))):
                obj = os.path.join(work, "fw", m + "_" + os.path.basename(src)[:-2] + ".o")
                os.makedirs(os.path.dirname(obj), exist_ok=True)
                ok, out = compile_obj(src, obj, ["-g"])
                if not ok:
                    sys.exit("mutate.py: the original %s does not compile:\n%s" % (src, out))
                self.objs[src] = obj
        self.lib = os.path.join(work, "libfw.a")
        if os.path.exists(self.lib):
            os.remove(self.lib)
        r = sh(["ar", "rcs", self.lib] + list(self.objs.values()))
        if r.returncode != 0:
            sys.exit("mutate.py: ar failed: " + r.stdout)
        self.support = []
        for src in sorted(glob.glob(os.path.join(ROOT, "tests", "support", "*.c"))):
            obj = os.path.join(work, "support_" + os.path.basename(src)[:-2] + ".o")
            r = sh([CC] + TEST_CFLAGS + ["-c", src, "-o", obj])
            if r.returncode != 0:
                sys.exit("mutate.py: %s does not compile:\n%s" % (src, r.stdout))
            self.support.append(obj)
        self.tests = {}
        for mod in ("safety", "ctrl"):
            self.tests[mod] = []
            for src in sorted(glob.glob(os.path.join(ROOT, "tests", mod, "test_*.c"))):
                obj = os.path.join(work, "t_" + mod + "_" + os.path.basename(src)[:-2] + ".o")
                r = sh([CC] + TEST_CFLAGS + ["-I" + os.path.join(ROOT, "tests", mod), "-c", src, "-o", obj])
                if r.returncode != 0:
                    sys.exit("mutate.py: %s does not compile:\n%s" % (src, r.stdout))
                self.tests[mod].append(obj)
        self.base_time = {}

    @staticmethod
    def ordered(src, tests):
        """The suites named after the file first (safety_sp.c: test_sp; safety_supervisor.c:
        test_supervisor*, test_sup_conformance), so that a mutant usually dies in seconds."""
        stem = os.path.basename(src)[:-2].split("_", 1)[-1]
        words = {stem, stem[:3]}

        def near(t):
            name = os.path.basename(t)[:-2].split("_test_", 1)[-1]
            return 0 if any(name.startswith(w) or ("_" + w) in name for w in words) else 1
        return sorted(tests, key=near)

    def suites_for(self, src):
        return (["safety", "ctrl"] if "/safety/" in src else ["ctrl"])

    def run_suites(self, src, mutant_obj, tag, limit=None):
        """(verdict, detail, seconds per test binary). verdict: pass | fail."""
        times = {}
        for mod in self.suites_for(src):
            for tobj in self.ordered(src, self.tests[mod]):
                exe = os.path.join(self.work, "bin_" + tag + "_" + os.path.basename(tobj)[:-2])
                cmd = [CC, tobj] + self.support + ([mutant_obj] if mutant_obj else []) + [self.lib] + TEST_LIBS + ["-o", exe]
                r = sh(cmd)
                if r.returncode != 0:
                    return "fail", "link: " + r.stdout.strip().splitlines()[-1][:200], times
                t0 = time.monotonic()
                tl = None
                if limit is not None:
                    tl = 3.0 * limit.get(tobj, 60.0) + 10.0
                try:
                    r = subprocess.run([exe], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                       timeout=tl, cwd=ROOT)
                    rc = r.returncode
                except subprocess.TimeoutExpired:
                    os.remove(exe)
                    return "fail", "timeout in " + os.path.basename(tobj)[:-2], times
                times[tobj] = time.monotonic() - t0
                os.remove(exe)
                if rc != 0:
                    return "fail", os.path.basename(tobj)[:-2] + " exit %d" % rc, times
        return "pass", "", times


def mutants_of(src, mdir, venv):
    os.makedirs(mdir, exist_ok=True)
    exe = os.path.join(venv, "bin", "mutate") if venv else shutil.which("mutate")
    r = sh([exe, src, "c", "--noCheck", "--mutantDir", mdir])
    if r.returncode != 0:
        sys.exit("mutate.py: universalmutator failed on %s:\n%s" % (src, r.stdout[-2000:]))
    base = os.path.basename(src)[:-2]
    found = glob.glob(os.path.join(mdir, base + ".mutant.*.c"))
    return sorted(found, key=lambda p: int(p.rsplit(".", 2)[-2]))


def diff_line(orig_lines, mutant):
    with open(mutant, encoding="utf-8", errors="replace") as fh:
        mut = fh.read().splitlines()
    for i, (a, b) in enumerate(zip(orig_lines, mut)):
        if a != b:
            return i + 1, a.strip(), b.strip()
    return 0, "", ""


def digest(path):
    with open(path, "rb") as fh:
        return hashlib.sha256(fh.read()).hexdigest()


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", required=True)
    ap.add_argument("--sample", type=int, default=20, help="mutants run per file (0: all)")
    ap.add_argument("--seed", type=int, default=17)
    ap.add_argument("--files", nargs="*", default=None, help="sources (default: firmware/safety, firmware/ctrl)")
    ap.add_argument("--venv", default=os.path.join(ROOT, "build", "venv"))
    a = ap.parse_args()
    out = os.path.abspath(a.out)
    os.makedirs(out, exist_ok=True)
    files = [os.path.abspath(f) for f in (a.files or DEFAULT_FILES)]
    t_start = time.monotonic()
    bench = Bench(os.path.join(out, "work"))
    print("mutate: narrow build ready (%d firmware objects, %d safety + %d ctrl test binaries)" %
          (len(bench.objs), len(bench.tests["safety"]), len(bench.tests["ctrl"])), flush=True)
    base_times = {}
    for mod in ("safety", "ctrl"):
        probe = os.path.join(ROOT, "firmware", mod, "x.c")
        verdict, detail, times = bench.run_suites(probe, None, "orig")
        if verdict != "pass":
            sys.exit("mutate.py: the unmutated tests fail (%s): fix them first" % detail)
        base_times.update(times)
    print("mutate: the unmutated suites pass (%.0f s for safety + ctrl)" % sum(base_times.values()), flush=True)
    results = {}
    for src in files:
        rel = os.path.relpath(src, ROOT)
        mdir = os.path.join(out, "mutants", os.path.basename(src)[:-2])
        if os.path.isdir(mdir):
            shutil.rmtree(mdir)
        allm = mutants_of(src, mdir, a.venv)
        # a seeded order over every mutant; drawn until `sample` of them have been run against
        # the tests (stillborn and equivalent ones do not count toward it)
        order = list(allm)
        random.Random("%d:%s" % (a.seed, rel)).shuffle(order)  # per file: the same whatever else runs
        with open(src, encoding="utf-8") as fh:
            orig_lines = fh.read().splitlines()
        # original and mutants are compiled from one path (the object records the file name)
        cur = os.path.join(bench.work, "cur", os.path.basename(src))
        os.makedirs(os.path.dirname(cur), exist_ok=True)
        shutil.copyfile(src, cur)
        ref = os.path.join(bench.work, "ref.o")
        compile_obj(cur, ref, ["-g0"])
        ref_digest = digest(ref)
        r = {"generated": len(allm), "drawn": 0, "judged": 0, "killed": 0, "survived": 0, "equivalent": 0,
             "stillborn": 0, "survivors": [], "killed_by": {}}
        for m in order:
            if a.sample and r["killed"] + r["survived"] >= a.sample:
                break
            r["drawn"] += 1
            mobj = os.path.join(bench.work, "mut.o")
            shutil.copyfile(m, cur)
            ok, _ = compile_obj(cur, mobj, ["-g0"])
            if ok and digest(mobj) == ref_digest:
                r["equivalent"] += 1
                continue
            if ok:
                ok, _ = compile_obj(cur, mobj, ["-g"])
            if not ok:
                r["stillborn"] += 1
                continue
            verdict, detail, _ = bench.run_suites(src, mobj, "mut", limit=base_times)
            if verdict == "fail":
                r["killed"] += 1
                k = detail.split(" ")[0]
                r["killed_by"][k] = r["killed_by"].get(k, 0) + 1
            else:
                r["survived"] += 1
                no, was, now = diff_line(orig_lines, m)
                r["survivors"].append({"mutant": os.path.basename(m), "line": no, "was": was, "now": now})
        n = r["killed"] + r["survived"]
        r["judged"] = n
        r["score"] = 100.0 * r["killed"] / n if n else None
        results[rel] = r
        print("mutate: %-38s %4d generated, %3d drawn: %3d killed, %3d survived, %3d equivalent, %3d stillborn%s"
              % (rel, r["generated"], r["drawn"], r["killed"], r["survived"], r["equivalent"], r["stillborn"],
                 ("  score %.1f %%" % r["score"]) if n else ""), flush=True)
        write_report(out, results, a, time.monotonic() - t_start)
    tot = {k: sum(v[k] for v in results.values()) for k in ("drawn", "judged", "killed", "survived", "equivalent", "stillborn")}
    n = tot["killed"] + tot["survived"]
    write_report(out, results, a, time.monotonic() - t_start)
    print("mutate: %d mutants run in %d files: %d killed, %d survived (score %s); %d equivalent, %d stillborn "
          "(sample %s per file, seed %d, %.0f s; report %s)" %
          (tot["judged"], len(results), tot["killed"], tot["survived"],
           ("%.1f %%" % (100.0 * tot["killed"] / n)) if n else "n/a", tot["equivalent"], tot["stillborn"],
           a.sample or "all", a.seed, time.monotonic() - t_start, os.path.join(out, "mutants.md")))
    return 0


def write_report(out, results, a, secs):
    with open(os.path.join(out, "results.json"), "w", encoding="utf-8") as fh:
        json.dump({"sample": a.sample, "seed": a.seed, "seconds": round(secs), "files": results}, fh, indent=1)
    with open(os.path.join(out, "mutants.md"), "w", encoding="utf-8") as fh:
        fh.write("# Mutation testing (generated by assurance/mutate.py)\n\n")
        fh.write("sample %s mutants per file, seed %d, %.0f s\n\n" % (a.sample or "all", a.seed, secs))
        fh.write("| file | generated | drawn | killed | survived | equivalent | stillborn | score |\n")
        fh.write("|---|---|---|---|---|---|---|---|\n")
        for rel, r in results.items():
            fh.write("| %s | %d | %d | %d | %d | %d | %d | %s |\n" % (
                rel, r["generated"], r["drawn"], r["killed"], r["survived"], r["equivalent"], r["stillborn"],
                ("%.1f %%" % r["score"]) if r["score"] is not None else "-"))
        fh.write("\n## Survivors\n\n")
        for rel, r in results.items():
            for s in r["survivors"]:
                fh.write("- %s:%d (%s): `%s` -> `%s`\n" % (rel, s["line"], s["mutant"], s["was"], s["now"]))


if __name__ == "__main__":
    sys.exit(main())

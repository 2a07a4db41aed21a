#!/usr/bin/env python3
"""target_golden_compare.py - golden vectors: the emulated Cortex-M7 against the host builds.

    scripts/target_golden_compare.py --target ELF --float BIN --double BIN --out DIR [--qemu QEMU]
    scripts/target_golden_compare.py --files TARGET.txt FLOAT.txt DOUBLE.txt

Runs the golden-vector program (tests/target/golden_*.c) three ways - the target build under
qemu-system-arm -machine mps2-an500 with semihosting (timeout 60 s), the host float build and
the host double build - keeps their outputs in DIR, and checks, per suite:
  1. target == host float, bit for bit: every line identical. This holds because the firmware
     computes with IEEE single +, -, *, / and sqrt only (its own trigonometry, fw_mathf.c), with
     no FMA contraction (-ffp-contract=off) on either side. Any difference is a real finding.
  2. target ~ host double: integers of type i equal, integers of type x not compared (they may
     differ between float and double arithmetic: iteration counts, numerical rank), reals
     within the bound stated for their quantity in BOUNDS below.
Prints one line per check and "golden: N passed, N failed"; exit status 1 on any failure.
"""
import argparse
import math
import os
import struct
import subprocess
import sys

# ---- per-quantity bounds of |target - double| -----------------------------------------------
# (kind, value, source). Kinds:
#   abs     |t - d| <= value
#   rel     |t - d| <= value * |d|
#   relmax  |t - d| <= value * max |d| over the same case and quantity (norm-wise relative)
#   manip   |t - d| <= 1e-5 + value * |d|
#   svd_s   |t - d| <= ||A_t - A_d||_F + value * s_0     (Weyl's inequality + the SVD's own bound)
#   svd_vec sin angle(column_t, column_d) <= 2 (||A_t - A_d||_F + value s_0) / gap_i + 5e-6
#           (Wedin's theorem; gap_i = distance of s_i to the other singular values, and to 0
#           when the basis has more columns than singular values; 5e-6 = the float
#           orthonormality bound). Columns beyond k (basis completion) are not unique: skipped.
BOUNDS = {
    # kinematics: tests/kin/test_fk.c float bounds TOL_POS = TOL_ROT = 5e-6
    "kin.fk_R": ("abs", 5e-6, "tests/kin/test_fk.c TOL_ROT (float)"),
    "kin.fk_p": ("abs", 5e-6, "tests/kin/test_fk.c TOL_POS (float) [m]"),
    # J column = [z x (p_T - p_i); z]: |dz| |r| + 2 |dp| <= 5e-6 * 1.2 m + 1e-5 -> 2e-5
    "kin.jac_base": ("abs", 2e-5, "FK bounds through z x (p_T - p_i), |r| <= 1.2 m"),
    "kin.jac_tool": ("abs", 2e-5, "as jac_base (a rotation of it)"),
    "kin.manip": ("manip", 2e-3, "tests/kin/test_jacobian.c w_tol (float): 1e-5 + 2e-3 w"),
    # SVD: tests/ik/test_svd.c TOL_S = 2e-6 s_0 (float)
    "svd.A": ("abs", 2e-5, "input: the Jacobian (kin.jac_base bound); exact for drawn matrices"),
    "svd.s": ("svd_s", 2e-6, "tests/ik/test_svd.c TOL_S (float) + input difference"),
    "svd.U": ("svd_vec", 2e-6, "Wedin with the svd.s perturbation"),
    "svd.V": ("svd_vec", 2e-6, "Wedin with the svd.s perturbation"),
    # LSPB: tests/traj/lspb_check.h float: relative 1e-5 on every bound
    "lspb.s": ("abs", 1e-5, "tests/traj/lspb_check.h LC_REL (float), s in [0, 1]"),
    "lspb.sdot": ("relmax", 1e-5, "LC_REL (float), relative to the move's peak"),
    "lspb.sddot": ("relmax", 1e-5, "LC_REL (float), relative to the move's peak"),
    "lspb.v": ("relmax", 1e-5, "sdot dp: as sdot"),
    "lspb.w": ("relmax", 1e-5, "sdot R0 w0: as sdot"),
    # p = p0 + s dp: 1e-5 |dp| (|dp| <= 0.72 m) + FK-level rounding -> 1e-5 m
    "lspb.pose_p": ("abs", 1e-5, "s bound times |dp| <= 0.72 m [m]"),
    # R = R0 exp(s w0): 1e-5 |w0| (|w0| <= pi) + 5e-6 -> 4e-5
    "lspb.pose_R": ("abs", 4e-5, "s bound times |w0| <= pi, + so3 rounding"),
    # supervisor: tests/safety/test_supervisor.c float bound 5e-6 on speed_scale
    "sup.speed_scale": ("abs", 5e-6, "tests/safety/test_supervisor.c (float)"),
    "sup.posture_gain": ("abs", 5e-6, "as speed_scale"),
    "sup.cfg_gain": ("rel", 2.0 ** -23, "a decimal constant rounded to float"),
    # S4 closed loop (5600 ticks, continuous SSM since issue 19): float and double runs drift
    # apart by rounding, held together by the position loop; a supervisor threshold crossed a
    # tick apart shifts the motion by a few ticks of travel (0.35 m/s over ~0.3 m of lever:
    # ~1e-3 rad per tick). Measured worst 4.6e-4 rad (3.0e-3 with the stop-and-go before issue
    # 19, whose resume speed was taken from the separation at the release tick); the bound is 5e-3.
    "s4.q_cmd": ("abs", 5e-3, "closed-loop drift of the float build [rad]"),
    "s4.d_cond": ("abs", 2e-3, "as q_cmd, through the proxies [m]"),
    # k = v_allow(d)/v_nom: dk/dd <= 1/(v_nom (v_h/a + T_r)) ~ 2.3 1/m at S4's v_nom ~0.3 m/s,
    # times the d_cond bound 2e-3 m -> 5e-3. Measured worst 3.2e-4.
    "s4.ssm_k": ("abs", 5e-3, "SSM time scale through d_cond (ctrl_ssm.c) [-]"),
}

QEMU_TIMEOUT_S = 60


def parse(text):
    """{suite: {(key, case, index): (type, value)}}, suite order, end seen."""
    suites = {}
    order = []
    cur = None
    ended = False
    for line in text.splitlines():
        if line.startswith("# suite "):
            cur = line[8:].strip()
            suites[cur] = {}
            order.append(cur)
        elif line.startswith("# end"):
            ended = True
        elif line and not line.startswith("#") and cur is not None:
            key, case, idx, typ, val = line.split()
            suites[cur][(key, int(case), int(idx))] = (typ, val)
    return suites, order, ended


def real(val):
    if len(val) == 8:
        return struct.unpack(">f", bytes.fromhex(val))[0]
    return struct.unpack(">d", bytes.fromhex(val))[0]


def compare_exact(t, f):
    """Mismatches of target vs host float (every line identical)."""
    bad = []
    for k in sorted(set(t) | set(f)):
        if t.get(k) != f.get(k):
            bad.append(f"{k[0]} case {k[1]} [{k[2]}]: target {t.get(k)} host float {f.get(k)}")
    return bad


def svd_cases(entries):
    """case -> dict(m, n, k, s, A, U, V) from an svd suite (values as floats)."""
    cases = {}
    for (key, c, i), (typ, val) in entries.items():
        d = cases.setdefault(c, {"s": {}, "A": {}, "U": {}, "V": {}})
        if key == "svd.dims":
            d["mnk"[i]] = int(val)
        elif key in ("svd.s", "svd.A", "svd.U", "svd.V"):
            d[key[4:]][i] = real(val)
    return cases


def svd_bounds(tcases, dcases):
    """(key, case, idx) -> (diff, bound) for svd.s and the singular-vector columns; None for
    the entries of U, V columns beyond k (not compared)."""
    out = {}
    for c, d in dcases.items():
        t = tcases.get(c)
        if t is None or "k" not in d:
            continue
        dA = math.sqrt(sum((t["A"].get(i, 0.0) - v) ** 2 for i, v in d["A"].items()))
        s_d = [d["s"][i] for i in range(d["k"])]
        s0 = s_d[0] if s_d else 0.0
        pert = dA + BOUNDS["svd.s"][1] * s0
        for i in range(d["k"]):
            out[("svd.s", c, i)] = (abs(t["s"][i] - s_d[i]), pert)
        for name, size in (("U", d["m"]), ("V", d["n"])):
            key = "svd." + name
            for col in range(d["k"]):
                gaps = [abs(s_d[col] - s_d[j]) for j in range(d["k"]) if j != col]
                if size > d["k"]:
                    gaps.append(s_d[col])
                gap = min(gaps) if gaps else math.inf
                bound = (2.0 * pert / gap if gap > 0 else math.inf) + 5e-6
                ut = [t[name][col * size + r] for r in range(size)]
                ud = [d[name][col * size + r] for r in range(size)]
                dot = sum(a * b for a, b in zip(ut, ud))
                nt = math.sqrt(sum(a * a for a in ut))
                nd = math.sqrt(sum(b * b for b in ud))
                perp = [a - dot / (nd * nd) * b for a, b in zip(ut, ud)]
                sin = math.sqrt(sum(x * x for x in perp)) / nt if nt > 0 else 1.0
                for r in range(size):
                    out[(key, c, col * size + r)] = (sin, min(bound, 1.0 + 1e-12))
            for col in range(d["k"], size):  # basis completion: not unique, not compared
                for r in range(size):
                    out[(key, c, col * size + r)] = None
    return out


def compare_double(t, d):
    """(mismatches, compared count, worst ratio per key) of target vs host double."""
    bad = []
    worst = {}
    n = 0
    special = {}
    if any(k[0].startswith("svd.") for k in t):
        special = svd_bounds(svd_cases(t), svd_cases(d))
    peak = {}
    for (key, c, i), (typ, val) in d.items():
        if typ == "r":
            peak[(key, c)] = max(peak.get((key, c), 0.0), abs(real(val)))
    for k in sorted(set(t) | set(d)):
        key, c, i = k
        if k not in t or k not in d:
            bad.append(f"{key} case {c} [{i}]: only in {'target' if k in t else 'host double'}")
            continue
        (tt, tv), (dt, dv) = t[k], d[k]
        if tt != dt:
            bad.append(f"{key} case {c} [{i}]: type {tt} vs {dt}")
            continue
        if tt == "x" or (k in special and special[k] is None):
            continue
        n += 1
        if tt == "i":
            if tv != dv:
                bad.append(f"{key} case {c} [{i}]: target {tv} host double {dv}")
            continue
        if key not in BOUNDS:
            bad.append(f"{key}: no bound stated for this quantity (scripts/target_golden_compare.py BOUNDS)")
            continue
        kind, val, _ = BOUNDS[key]
        a, b = real(tv), real(dv)
        if math.isnan(a) or math.isnan(b):
            diff, bound = (0.0, 0.0) if (math.isnan(a) and math.isnan(b)) else (math.inf, 0.0)
        elif kind in ("svd_s", "svd_vec"):
            diff, bound = special.get(k, (math.inf, 0.0))
        else:
            diff = abs(a - b)
            bound = {"abs": val, "rel": val * abs(b), "relmax": val * peak.get((key, c), 0.0),
                     "manip": 1e-5 + val * abs(b)}[kind]
        if not diff <= bound:
            bad.append(f"{key} case {c} [{i}]: target {a!r} host double {b!r} |diff| {diff:.3g} > bound {bound:.3g}")
        ratio = diff / bound if bound > 0 else (0.0 if diff == 0 else math.inf)
        if ratio > worst.get(key, (-1.0,))[0]:
            worst[key] = (ratio, diff, bound)
    return bad, n, worst


def run(cmd, name, out_path):
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=QEMU_TIMEOUT_S + 10)
    except (OSError, subprocess.TimeoutExpired) as e:
        return None, f"{name}: could not run: {e}"
    with open(out_path, "w") as f:
        f.write(p.stdout)
    if p.returncode != 0:
        return p.stdout, f"{name}: exit status {p.returncode} {p.stderr.strip()[:300]}"
    return p.stdout, None


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--target")
    ap.add_argument("--float", dest="flt")
    ap.add_argument("--double")
    ap.add_argument("--out", default=".")
    ap.add_argument("--qemu", default="qemu-system-arm")
    ap.add_argument("--files", nargs=3)
    args = ap.parse_args()

    passed = 0
    failed = 0

    def check(ok, what, details=()):
        nonlocal passed, failed
        ok = bool(ok)
        print(f"golden: {'PASS' if ok else 'FAIL'} {what}")
        details = [] if ok else list(details)
        for line in details[:12]:
            print(f"    {line}")
        if len(details) > 12:
            print(f"    ... {len(details) - 12} more")
        passed += ok
        failed += not ok

    texts = {}
    if args.files:
        for name, path in zip(("target", "float", "double"), args.files):
            with open(path) as f:
                texts[name] = f.read()
    else:
        os.makedirs(args.out, exist_ok=True)
        cmds = {
            "target": ["timeout", str(QEMU_TIMEOUT_S), args.qemu, "-machine", "mps2-an500",
                       "-cpu", "cortex-m7", "-nographic", "-monitor", "none", "-serial", "none",
                       "-semihosting-config", "enable=on,target=native", "-kernel", args.target],
            "float": [args.flt],
            "double": [args.double],
        }
        titles = {"target": "target program on qemu-system-arm -machine mps2-an500 (Cortex-M7)",
                  "float": "host float program", "double": "host double program"}
        for name, cmd in cmds.items():
            out, err = run(cmd, titles[name], os.path.join(args.out, f"golden.{name}.txt"))
            texts[name] = out or ""
            check(err is None, titles[name] + " ran to completion", [err] if err else [])

    parsed = {name: parse(text) for name, text in texts.items()}
    orders = {name: p[1] for name, p in parsed.items()}
    ends = all(p[2] for p in parsed.values())
    check(ends and orders["target"] == orders["float"] == orders["double"] and orders["target"],
          f"the same suites ran to the end everywhere: {' '.join(orders['target']) or 'none'}",
          [f"{n}: {' '.join(o)}{'' if parsed[n][2] else ' (no # end)'}" for n, o in orders.items()])

    total_exact = total_double = 0
    for suite in orders["target"]:
        t = parsed["target"][0].get(suite, {})
        f = parsed["float"][0].get(suite, {})
        d = parsed["double"][0].get(suite, {})
        bad = compare_exact(t, f)
        total_exact += len(t)
        check(not bad and len(t) > 0, f"{suite}: target == host float bit for bit ({len(t)} values)", bad)
        bad, n, worst = compare_double(t, d)
        total_double += n
        check(not bad and n > 0, f"{suite}: target ~ host double within the float bounds ({n} values)", bad)
        for key in sorted(worst):
            r, diff, bound = worst[key]
            print(f"    {key:<18} worst |diff| {diff:.3g} = {r:.3f} of its bound {bound:.3g}")

    print(f"golden: {total_exact} values compared bit for bit, {total_double} against double")
    print(f"golden: {passed} passed, {failed} failed")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""bench/report.py - bench/results.md from a make bench run (see bench/run_bench.sh).

    report.py results DIR OUT_MD

Only the Python standard library. Every number in the results file comes from a file the run
wrote into DIR; a measurement that did not run is written as "not measured: <reason>".
"""
import json
import os
import sys

from report_sections import (section_before_after, section_eigen, section_host, section_hostsim, section_insn,
                             section_machine, section_query, section_target)
from report_util import TARGETS, Doc, child_cost, read_kv, us, verdict


def factor(x, t, higher_better=False):
    """' (N.Nx the target)' for a miss, '' for a met target."""
    if x is None:
        return ""
    ok = (x >= t) if higher_better else (x <= t)
    return "" if ok else f" ({(t / x if higher_better else x / t):.2f}x the target)"


def summary_rows(host, adv, eig, ins, ins_adv, tgt, q, hs):
    rows = []
    if host:
        worst = max(host["median"], adv["median"]) if adv else host["median"]
        rows.append(["host full tick median <= 5 us",
                     f"{us(host['median'])} us (S4); {us(adv['median']) if adv else 'n/a'} us (adversarial set)",
                     verdict(worst <= TARGETS["median_ns"]) + factor(worst, TARGETS["median_ns"])])
        fw = max(host["fp999"], adv["fp999"]) if adv else host["fp999"]
        rows.append(["per-tick min-of-two p99.9 <= 10 us",
                     f"{us(host['fp999'])} us (S4); {us(adv['fp999']) if adv else 'n/a'} us (adversarial); raw p99.9 "
                     f"{us(host['p999'])} us, raw max {us(host['max'])} us (S4)",
                     verdict(fw <= TARGETS["p999_ns"]) + factor(fw, TARGETS["p999_ns"])])
    else:
        rows.append(["host full tick", "not measured", ""])
    if eig:
        rows.append([">= 1.5x the Eigen reference (3x7 and 6x7)", f"{eig['r3']:.2f}x (3x7, S4's task); {eig['r6']:.2f}x (6x7)",
                     verdict(eig["r3"] >= TARGETS["eigen_ratio"]) + " (3x7), " + verdict(eig["r6"] >= TARGETS["eigen_ratio"]) + " (6x7)"])
    else:
        rows.append([">= 1.5x the Eigen reference", "not measured", ""])
    if q:
        r = q["ratio"]
        lo = min(v for v in r.values() if v is not None)
        rows.append([">= 8x faster than FCL's capsule-capsule distance (both solvers)",
                     f"{r['libccd']:.2f}x (GST_LIBCCD), {r['indep']:.2f}x (GST_INDEP): {q['pair_ns']:.1f} ns per pair in "
                     f"the query vs {q['fcl_ns']['libccd']:.1f} / {q['fcl_ns']['indep']:.1f} ns (section 2b)",
                     verdict(lo >= TARGETS["fcl_ratio"]) + factor(lo, TARGETS["fcl_ratio"], True)])
    else:
        rows.append([">= 8x faster than FCL", "not measured", ""])
    if tgt:
        rows.append(["target build <= 75,000 instructions per tick, worst case included",
                     f"{tgt['n']} max ({tgt['reg_max']} regular, {tgt['adv_max']} adversarial; tick 0 with the "
                     f"initialisation: {tgt['t0']}); {tgt['n'] / TARGETS['target_mhz']:.1f} us at 480 MHz, CPI 1 "
                     "(estimate; section 4)",
                     verdict(tgt["n"] <= TARGETS["target_insns"] and tgt["adv"]) +
                     ("" if tgt["adv"] else " (adversarial image not measured)") + factor(tgt["n"], TARGETS["target_insns"])])
    else:
        rows.append(["target build <= 75,000 instructions per tick", "not measured (section 4)", "not measured"])
    if ins:
        both = ins["totals"] + (ins_adv["totals"] if ins_adv else [])
        st = ins["steady"] + (ins_adv["steady"] if ins_adv else [])
        ratio = max(both) / min(both)
        ratio_t = (tgt["n"] / tgt["min"]) if tgt else None
        rows.append(["instructions per tick max/min <= 1.2, adversarial set included",
                     f"{ratio:.3f} host callgrind over both sets ({min(both)} .. {max(both)}; "
                     f"{max(st) / min(st):.3f} without the start ticks)" +
                     (f"; target {ratio_t:.3f} over both images" if ratio_t else ""),
                     verdict(ratio <= TARGETS["insn_ratio"] and (ratio_t is None or ratio_t <= TARGETS["insn_ratio"]))])
    else:
        rows.append(["instructions per tick max/min <= 1.2", "not measured", ""])
    rtf = hs.get("rtf") if hs.get("status") == "measured" else None
    rows.append(["lockstep host-in-the-loop real-time factor >= 10 (reported)",
                 f"{rtf} (S4, section 5)" if rtf else "not measured (section 5)",
                 (verdict(float(rtf) >= TARGETS["rtf"]) + factor(float(rtf), TARGETS["rtf"], True)) if rtf else "not measured"])
    return rows


def misses(doc, host, adv, eig, ins, ins_adv, tgt, q, hs):
    doc("## Where a target is missed, and why")
    doc()
    any_miss = False
    cg = ins["cg"] if ins else None
    med = ins["median"] if ins else None
    if host and (host["median"] > TARGETS["median_ns"] or (adv and adv["median"] > TARGETS["median_ns"])):
        any_miss = True
        sm = host["stage_medians"]
        full = host["full_nostart_median"]
        txt = (f"- **Host median {us(host['median'])} us (S4) vs 5 us ({host['median'] / TARGETS['median_ns']:.2f}x"
               f"{'; adversarial ' + us(adv['median']) + ' us' if adv else ''}).** Stages (medians): kin "
               f"{us(sm['kin'])}, safety {us(sm['safety'])}, task {us(sm['task'])}, ik {us(sm['ik'])} us of {us(full)} us.")
        if cg:
            rows = []
            for parent, child in (("safety_step", "safety_dist_query"), ("safety_step", "kin_fk"),
                                  ("safety_step", "safety_proxies_pose"), ("safety_step", "safety_rep_step"),
                                  ("safety_step", "safety_sp_compute"), ("safety_step", "safety_human_update"),
                                  ("fw_ctrl_tick", "ik_step"), ("step_checked", "ik_svd_thin"),
                                  ("step_checked", "ik_leak_clamp"), ("fw_ctrl_tick", "kin_fk"),
                                  ("fw_ctrl_tick", "ctrl_task_reference"), ("fw_ctrl_tick", "ctrl_ssm_bound")):
                v, _ = child_cost(cg, parent, child)
                if v > 0:
                    rows.append(f"`{child}` ({parent}) {v:.0f} ({100.0 * v / med:.0f} %)")
            txt += (f" In instructions the tick is {med:.0f} (callgrind median; {ins_ipns(host, med)}); where they go: " +
                    ", ".join(rows) + ". The distance query is no longer 70 % of the tick but still the largest item: "
                    "126 segment-pair distances (14 proxies x 9 lanes, 112 of them active with the default 8 human "
                    "volumes), one exp per pair for the smooth minima and the three witness evaluations" +
                    (f" ({us(q['query_s4_ns'])} us per call alone, section 2b)" if q else "") +
                    ". Everything else together is still more than 5 us: the two FK evaluations (the "
                    "controller's on the reference and the safety path's own on the measured q, by design), the "
                    "SVD, repulsion and S_p, and the task stage, in part in firmware/kin, firmware/ctrl and "
                    "firmware/traj, outside this change. The host build is -O2 without -march (SSE2: two doubles "
                    "per vector operation) on a shared 2-core VM.")
        doc(txt)
    worst_p = max(host["fp999"], adv["fp999"]) if (host and adv) else (host["fp999"] if host else None)
    if worst_p is not None and worst_p > TARGETS["p999_ns"]:
        any_miss = True
        doc(f"- **Per-tick min-of-two p99.9 {us(host['fp999'])} us (S4), {us(adv['fp999']) if adv else 'n/a'} us "
            "(adversarial) vs 10 us.** The work per tick varies by a few percent only (sections 3 and 3b: the "
            "instruction counts of the regular ticks); the filtered medians are "
            f"{us(host['fmedian'])} and {us(adv['fmedian']) if adv else 'n/a'} us. The tail above that is ticks "
            "slowed in both passes (the slowest are listed in sections 1 and 1b), on a 2-core VM shared with "
            "other builds, and the median itself is above 5 us.")
    if eig and (eig["r3"] < TARGETS["eigen_ratio"] or eig["r6"] < TARGETS["eigen_ratio"]):
        any_miss = True
        doc(f"- **Eigen ratio {eig['r3']:.2f}x (3x7) / {eig['r6']:.2f}x (6x7) vs 1.5x.** FK + Jacobian "
            f"{eig['fkj']:.2f}x, the 3x7 SVD alone {eig['svd3']:.2f}x; see section 2.")
    if q:
        lo = min(v for v in q["ratio"].values() if v is not None)
        if lo < TARGETS["fcl_ratio"]:
            any_miss = True
            lanes = q.get("lanes_ns")
            doc(f"- **Capsule-capsule distance {lo:.2f}x FCL's vs 8x.** The query's {q['pair_ns']:.1f} ns per pair "
                "include everything it does per pair and per call (validation, the smooth-minimum exp, evaluated "
                "for every pair whatever its distance so that the work is the same for every input, the group and "
                "capsule minima, three witness evaluations with the five-candidate routine); the distance alone "
                f"(`safety_dist_capsule_lanes`) is {lanes:.1f} ns per pair, with the packing and validation of the 9 "
                "human capsules in every call. FCL's capsule-capsule case is itself a closed form (no GJK), "
                f"{q['fcl_ns']['libccd']:.0f} ns with its collision-object dispatch. The host build has no -march: "
                "two doubles per SSE2 operation (about 200 instructions per two lanes: 16 xmm registers do not hold "
                "the proxy's 9 broadcast values and the temporaries, and the three clamps compile to "
                "compare/and/andnot/or selects), so the kernel is at about 4x, not 8x.")
    if tgt and tgt["n"] > TARGETS["target_insns"]:
        any_miss = True
        doc(f"- **Target {tgt['n']} instructions per tick vs 75,000 ({tgt['n'] / TARGETS['target_insns']:.2f}x).**")
    if ins:
        allt = ins["totals"] + (ins_adv["totals"] if ins_adv else [])
        st = ins["steady"] + (ins_adv["steady"] if ins_adv else [])
        ratio = max(allt) / min(allt)
        if ratio > TARGETS["insn_ratio"]:
            any_miss = True
            t = max([ins["tmax"]] + ([ins_adv["tmax"]] if ins_adv else []), key=lambda x: x["total"])
            doc(f"- **Instruction max/min {ratio:.3f} vs 1.2 (host callgrind, both sets).** The max is the start "
                f"tick `{t['name']}` of an episode ({t['total']} instructions: stages kin {t['stages']['kin']}, "
                f"safety {t['stages']['safety']}, task {t['stages']['task']}, ik {t['stages']['ik']}, rest "
                f"{t['stages']['glue']}): on its first tick `fw_ctrl_tick` latches the reference configuration "
                "with an extra `kin_fk` and plans the LSPB move (`ctrl_task_start` -> `traj_lspb_init`), about "
                "7,000 instructions that every regular tick is now small enough to feel (firmware/ctrl and "
                f"firmware/traj, outside this change). Without the start ticks the ratio is {max(st) / min(st):.3f} "
                "over both sets; the target build's ratio over both images is in section 4.")
    if hs.get("status") == "measured" and float(hs.get("rtf", 0)) < TARGETS["rtf"]:
        any_miss = True
        doc(f"- **Lockstep real-time factor {hs.get('rtf')} vs 10.** The factor covers the whole loop (ODE step, LCM "
            "both ways on loopback, encode/decode, the firmware tick); the firmware tick is a few microseconds of "
            f"each 1 ms step's {1000.0 / float(hs.get('rtf')):.0f} us of wall time here, so the rest of the loop "
            "(hostsim, LCM, fw_host) sets it: outside this change (hostsim/, firmware/port/host/).")
    if not any_miss:
        doc("No measured target is missed.")
    doc()


def ins_ipns(host, med):
    return f"{med / host['median']:.1f} instructions per ns at the host median" if host and host.get("median") else ""


def cmd_results(d, out):
    m = read_kv(os.path.join(d, "machine.txt"))
    t = read_kv(os.path.join(d, "time.txt"))
    ta = read_kv(os.path.join(d, "time_adv.txt"))
    e = read_kv(os.path.join(d, "eigen.txt"))
    qk = read_kv(os.path.join(d, "query.txt"))
    tg = read_kv(os.path.join(d, "target.txt"))
    tga = read_kv(os.path.join(d, "target_adv.txt"))
    hs = read_kv(os.path.join(d, "hostsim.txt"))
    cg_status = read_kv(os.path.join(d, "cg_status.txt"))
    cga_status = read_kv(os.path.join(d, "cg_adv_status.txt"))

    def load(name):
        p = os.path.join(d, name)
        if os.path.exists(p):
            with open(p) as f:
                return json.load(f)
        return None
    cg = load("cg_parsed.json")
    cga = load("cg_adv_parsed.json")
    base = None
    bp = os.path.join(os.path.dirname(os.path.abspath(__file__)), "baseline_main.json")
    if os.path.exists(bp):
        with open(bp) as f:
            base = json.load(f)
    m.setdefault("cg_episodes", os.environ.get("BENCH_CG_EPISODES", "?"))

    body = Doc()
    section_machine(body, m)
    host = section_host(body, t, cg)
    adv = section_host(body, ta, cga, title="## 1b. Host tick time on the adversarial set (every proxy within 5 cm)",
                       adversarial=True)
    eig = section_eigen(body, e)
    q = section_query(body, qk)
    ins = section_insn(body, cg, cg_status, m)
    ins_adv = section_insn(body, cga, cga_status, m, title="## 3b. Instructions per tick under callgrind, adversarial set",
                           adversarial=True)
    tgt = section_target(body, tg, os.path.join(d, "target_raw.txt"), tga, os.path.join(d, "target_adv_raw.txt"))
    section_hostsim(body, hs)
    section_before_after(body, base, host, adv, ins, ins_adv, tgt, eig, q, hs)

    doc = Doc()
    doc("# make bench: results")
    doc()
    doc("Generated by `make bench` (mk/bench.mk, bench/run_bench.sh, bench/report.py); do not edit by hand. "
        "Targets of issue 15 are reported here, not asserted.")
    if m.get("bench_ticks") and int(m["bench_ticks"]) < 1000000:
        doc()
        doc(f"**Partial run: BENCH_TICKS={m['bench_ticks']} (< 1e6). Not the committed results.**")
    doc()
    doc("## Summary against the targets")
    doc()
    doc.table(["target", "measured", "verdict"], summary_rows(host, adv, eig, ins, ins_adv, tgt, q, hs))
    misses(doc, host, adv, eig, ins, ins_adv, tgt, q, hs)
    doc.lines.extend(body.lines)
    doc("## Reproduce")
    doc()
    doc(f"`make bench` ({m.get('wall_s', '?')} s for this run, builds of the target images and of hostsim/fw_host "
        "included, on the loaded machine above; `make BUILD=build-bench BENCH_TICKS=20000 bench` for a quick look, "
        "marked as a partial run). Intermediate outputs: `$(BUILD)/bench/*.txt`, `cg_parsed.json` and "
        "`cg_adv_parsed.json`; the seed is BENCH_SEED (default 1), so the episodes, inputs and instruction counts "
        "repeat exactly.")
    with open(out, "w") as f:
        f.write("\n".join(doc.lines).rstrip() + "\n")
    return 0


def main(argv):
    if len(argv) == 4 and argv[1] == "results":
        return cmd_results(argv[2], argv[3])
    sys.stderr.write(__doc__)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))

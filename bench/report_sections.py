"""bench/report_sections.py - the sections of bench/results.md (one function each), from the
key=value files of bench/run_bench.sh and cgparse.py's JSON."""
import collections
import re
import statistics

from report_util import STAGES, TARGETS, num, us, verdict


def section_machine(doc, m):
    doc("## Machine and build")
    doc()
    doc.table(["", ""], [
        ["date", m.get("date", "?")],
        ["git commit", f"`{m.get('git_commit', '?')}` ({m.get('git_subject', '')})"],
        ["uncommitted changes", f"{m.get('git_dirty_firmware', '?')} files under firmware/ "
                                "(the run measures the working tree)"],
        ["CPU", f"{m.get('cpu_model', '?')}, {m.get('cpu_mhz', '?')} MHz (AVX2: {m.get('cpu_flags_avx2')}, "
                f"FMA: {m.get('cpu_flags_fma')}; neither is used: no -march)"],
        ["cores", f"{m.get('cores_usable', '?')} usable of {m.get('cores_online', '?')}, "
                  f"{m.get('threads_per_core', '?')} thread(s) per core, hypervisor: {m.get('hypervisor') or 'none'}"],
        ["kernel", m.get("kernel", "?")],
        ["load average (1, 5, 15 min)", f"start {m.get('loadavg_start', '?')}, end {m.get('loadavg_end', '?')} "
                                        "(other builds share the machine; see the notes on the maxima)"],
        ["C compiler", m.get("cc", "?")],
        ["C++ compiler", m.get("cxx", "?")],
        ["libm", "glibc picks its FMA variants of exp and sincos at run time on this CPU (ifunc); the firmware "
                 "and the Eigen reference call the same libm"],
        ["valgrind", m.get("valgrind", "?")],
        ["QEMU / arm gcc", f"{m.get('qemu', '?')} / {m.get('arm_cc', '?')}"],
        ["firmware flags (libfw.a)", f"`{m.get('fw_cflags', '?')}`"],
        ["bench C flags", f"`{m.get('bench_cflags', '?')}`"],
        ["bench C++ flags (Eigen)", f"`{m.get('bench_cxxflags', '?')}`"],
        ["whole run", f"{m.get('wall_s', '?')} s"],
    ])


ADV_PERSON = ("the adversarial set of issue 15 instead of the synthetic person's motion: every tick the "
              "skeleton is rebuilt around the measured posture (`bench/bench_adv.c`: right arm along one side of "
              "the link chain, left arm along the other, torso and head beside links 2 and 4, each joint's volume "
              "2 cm outside its proxy), so every proxy is within 5 cm of a human volume (measured per tick in "
              "section 3b), the frame is a valid one (accepted: no FAULT) and the supervisor holds; the start "
              "posture is drawn until that holds")


def section_host(doc, t, cg, title="## 1. Host tick time (S4, kinematic plant, synthetic person)", adversarial=False):
    doc(title)
    doc()
    if not t:
        doc("not measured: bench_tick time wrote nothing")
        return {}
    n = int(num(t, "ticks", 0))
    person = (ADV_PERSON if adversarial else
              "a seeded random person (stand point, reach point, reach time, hold, withdraw)")
    doc(f"Method: {t.get('episodes')} episodes of {t.get('episode_ticks')} ticks = {n} ticks of scenario S4 "
        "(LSPB + person + null-space secondaries, 1 ms) at default configuration, closed loop on the kinematic "
        "plant (`sim_plant`, ideal servo) with the synthetic person (`sim_human`). Each episode starts from a "
        "seeded random posture uniform inside the joint limits less 10 % of each range (every link origin above "
        f"the tabletop), and has {person}; "
        "the skeleton arrives every tick (1 kHz instead of 30 Hz), so every tick also validates a frame and "
        "rebuilds the capsules. Each `fw_ctrl_tick` call is timed with `clock_gettime(CLOCK_MONOTONIC)` "
        f"around it; the process is pinned to CPU {t.get('pinned_cpu')} (`sched_setaffinity`); "
        f"{t.get('warm_episodes', '?')} untimed episodes (other seeds) warm it up. The bench links its own HAL (`bench/bench_hal.c`): "
        "`fw_hal_cycles` = CLOCK_MONOTONIC in ns, so the tick's own budget check runs on the real clock.")
    doc()
    rows = []
    for key, label in (("full", "full tick, all ticks"), ("full_nostart", "full tick without the start tick of each episode"),
                       ("self", "the tick's own measurement (`tel.compute_cycles`, ns)"),
                       ("replay", "full tick again in the replay pass (same inputs, after its stages)"),
                       ("filtered", "per tick min(first pass, replay): most preemption filtered out")):
        rows.append([label, t.get(f"{key}.n"), us(num(t, f"{key}.min")), us(num(t, f"{key}.median")),
                     us(num(t, f"{key}.mean")), us(num(t, f"{key}.p99")), us(num(t, f"{key}.p999")),
                     us(num(t, f"{key}.max"))])
    doc.table(["us", "ticks", "min", "median", "mean", "p99", "p99.9", "max"], rows)
    doc(f"One timing pair (two `clock_gettime` calls back to back) costs {num(t, 'clock_pair.median', 0):.0f} ns "
        "(median); it is included in every figure above and below and not subtracted.")
    doc()
    doc("**Stages alone, same inputs.** A second pass replays exactly the same episodes; before every tick "
        "(except the start tick, which has no reference configuration yet) it copies the controller state and "
        "times each stage on the copy, calling the module functions directly with the inputs `fw_ctrl_tick` "
        "builds for them; then the real tick runs (timed again: the replay row above). The replay's HAL returns the durations the first "
        "pass measured, so it takes the same overrun decisions and sees bit-identical inputs "
        f"(q_cmd streams identical: **{t.get('same_inputs')}**; stage outputs equal to the tick's own "
        f"telemetry on {int(num(t, 'replay_ticks', 0)) - int(num(t, 'replay_mismatch', 0))} of "
        f"{t.get('replay_ticks')} ticks).")
    doc()
    med_full = num(t, "full_nostart.median")
    rows = []
    for key, _, label in STAGES + [("sum", (), "sum of the four, per tick")]:
        med = num(t, f"stage.{key}.median")
        share = f"{100.0 * med / med_full:.1f} %" if (med is not None and med_full) else ""
        rows.append([label, us(num(t, f"stage.{key}.min")), us(med), us(num(t, f"stage.{key}.p99")),
                     us(num(t, f"stage.{key}.max")), share])
    doc.table(["stage (us)", "min", "median", "p99", "max", "median / full-tick median"], rows)
    s_sum = num(t, "stage.sum.median")
    if s_sum is not None and med_full:
        doc(f"The rest of the tick (reading inputs, the final gate and acceleration guard, integration, monitors, "
            f"telemetry, `fw_so3_log` of the TCP, two clock reads) is about {us(med_full - s_sum)} us "
            "(full-tick median less the median of the per-tick stage sums).")
        doc()
    modes = [(k.split(".", 1)[1], int(v)) for k, v in t.items() if k.startswith("mode.") and int(v) > 0]
    phases = [(k.split(".", 1)[1], int(v)) for k, v in t.items() if k.startswith("phase.") and int(v) > 0]
    sweeps = [(k.split(".", 1)[1], int(v)) for k, v in t.items() if k.startswith("sweeps.")]
    doc("What the timed ticks did: supervisor mode after the tick " +
        ", ".join(f"{m} {100.0 * c / n:.1f} %" for m, c in modes) + "; LSPB phase " +
        ", ".join(f"{p} {100.0 * c / n:.1f} %" for p, c in phases) + "; SVD sweeps " +
        ", ".join(f"{s}: {c}" for s, c in sweeps) + f". Ticks that returned an error: {t.get('bad_status')}; "
        f"ticks that overran the 0.6 ms budget on the real clock: {t.get('overruns')}.")
    doc()
    slow = [v for k, v in sorted(t.items()) if k.startswith("slowest.")]
    if slow:
        doc("The five slowest full ticks, and the same ticks' stages in the replay:")
        doc()
        for s in slow:
            doc(f"- {s}")
        doc()
    fslow = [v for k, v in sorted(t.items()) if k.startswith("filtered_slowest.")]
    if fslow:
        doc("The five slowest ticks after filtering (the slower of the two passes is dropped per tick):")
        doc()
        for s in fslow:
            doc(f"- {s}")
        doc()
    return {"median": num(t, "full.median"), "max": num(t, "full.max"), "p999": num(t, "full.p999"),
            "p99": num(t, "full.p99"), "fmax": num(t, "filtered.max"), "fp999": num(t, "filtered.p999"),
            "fmedian": num(t, "filtered.median"),
            "stage_sum_max": num(t, "stage.sum.max"), "stage_medians": {k: num(t, f"stage.{k}.median") for k, _, _ in STAGES},
            "full_nostart_median": med_full}


def section_eigen(doc, e):
    doc("## 2. Firmware against an Eigen reference (FK + Jacobian + SVD + DLS + null space)")
    doc()
    if not e:
        doc("not measured: bench_eigen wrote nothing")
        return None
    doc(f"Method: {e.get('t3.inputs', '?')} seeded random joint vectors uniform inside the joint limits, random task "
        f"twists and secondaries, λ = {e.get('lambda')}; {e.get('calls')} calls of each version, interleaved input "
        "by input with the order alternating, each call timed with `clock_gettime` around it, in one process "
        f"pinned to CPU {e.get('pinned_cpu')}. Firmware: `kin_fk` + `kin_jacobian` + `ik_svd_thin` (the tick's SVD: no "
        "completion of V, issue 15) + `ik_svd_rank` + "
        "`ik_dls_apply` + `ik_nullspace_projector` (N = I - V_r V_r^T) + `fw_mat_apply`. Eigen "
        f"{e.get('eigen_version')} (`bench/bench_eigen.cpp`, -DNDEBUG): modified-DH FK as `Matrix4d` products "
        "Rx Tx Rz Tz, geometric Jacobian, `JacobiSVD<Matrix<double,m,7>>(J, ComputeFullU | ComputeFullV)`, "
        "`qdot = V diag(s/(s^2+λ^2)) U^T xdot + (I - V_r V_r^T) b`. m = 3 is S1-S4's translational task (the "
        "one S4 runs), m = 6 the full pose task (S5). Same compiler flags for both, no -march.")
    doc()
    rows = []
    for key, label in (("fkj", "FK + 6x7 Jacobian"), ("t3.solve", "3x7 task: FK + J + SVD + DLS + N b (S4)"),
                       ("t3.svd", "3x7 SVD alone"), ("t6.solve", "6x7 task: FK + J + SVD + DLS + N b"),
                       ("t6.svd", "6x7 SVD alone")):
        diff_key = key.split(".")[0] + ".max_abs_diff"
        rows.append([label, us(num(e, f"{key}.fw.median")), us(num(e, f"{key}.eigen.median")),
                     us(num(e, f"{key}.fw.p99")), us(num(e, f"{key}.eigen.p99")),
                     f"{num(e, f'{key}.ratio_median', 0):.2f}x",
                     e.get(diff_key, "") if "svd" not in key else "(see the solve)"])
    doc.table(["work", "firmware median (us)", "Eigen median (us)", "firmware p99", "Eigen p99",
               "Eigen / firmware (medians)", "max abs qdot (or J) difference"], rows)
    d3, d6 = num(e, "t3.max_abs_diff"), num(e, "t6.max_abs_diff")
    doc(f"Same result: max |qdot_fw - qdot_Eigen| = {d3:.2e} rad/s (3x7) and {d6:.2e} rad/s (6x7) over all inputs "
        f"(|qdot| up to {num(e, 't3.max_abs_qdot', 0):.2f} rad/s), both <= 1e-9: "
        f"**{'yes' if (d3 is not None and d6 is not None and max(d3, d6) <= 1e-9) else 'NO'}**; rank-deficient "
        f"inputs: {e.get('t3.rank_deficient')} (3x7), {e.get('t6.rank_deficient')} (6x7).")
    doc()
    return {"r3": num(e, "t3.solve.ratio_median"), "r6": num(e, "t6.solve.ratio_median"),
            "svd3": num(e, "t3.svd.ratio_median"), "fkj": num(e, "fkj.ratio_median"),
            "t3_fw": num(e, "t3.solve.fw.median"), "t3_svd_fw": num(e, "t3.svd.fw.median"),
            "fkj_fw": num(e, "fkj.fw.median")}


def section_insn(doc, cg, cg_status, m, title="## 3. Instructions per tick under callgrind (host build)",
                 adversarial=False):
    doc(title)
    doc()
    if adversarial and cg and cg.get("ok"):
        covers = [float(t["info"]["cover"]) for t in cg["ticks"] if "cover" in t.get("info", {})]
        if covers:
            doc(f"The adversarial set of section 1b (`BENCH_ADV=1`, {m.get('cg_adv_episodes', '?')} episodes). "
                "How close the person is, per measured tick: the largest over the 14 proxies of the distance to the "
                f"nearest human volume is {min(covers):.4f} .. {max(covers):.4f} m (median "
                f"{statistics.median(covers):.4f} m); every proxy within 5 cm on {sum(c <= 0.05 for c in covers)} of "
                f"{len(covers)} measured ticks.")
            doc()
    if not cg or not cg.get("ok"):
        reason = (cg or {}).get("reason") or cg_status.get("reason") or "callgrind did not run"
        doc(f"not measured: {reason}")
        return None
    ticks = cg["ticks"]
    eps = (f"{m.get('cg_adv_episodes', '?')} adversarial S4 episodes as in section 1b, `BENCH_ADV=1`"
           if adversarial else f"{m.get('cg_episodes', '?')} S4 episodes as in section 1")
    doc(f"Method: `valgrind --tool=callgrind --collect-atstart=no --toggle-collect=bench_tick_measured "
        f"--combine-dumps=yes` on `bench_tick callgrind` ({eps}, "
        "different posture/person draws per episode): callgrind counts only inside `bench_tick_measured` "
        "(a noinline function containing only the `fw_ctrl_tick` call) and the driver dumps the counts after "
        f"every measured tick (`CALLGRIND_DUMP_STATS_AT`). Measured: tick 0 of every episode and a seeded random "
        f"subset of the others, {len(ticks)} ticks in all. The HAL clock is stopped in this run (no clock reads "
        "counted, never an overrun). Counts are x86-64 instructions of the host -O2 build, libm included.")
    doc()

    def stats_row(label, xs):
        xs = sorted(xs)
        if not xs:
            return [label, 0, "", "", "", "", ""]
        return [label, len(xs), xs[0], f"{statistics.median(xs):.0f}", f"{statistics.mean(xs):.0f}", xs[-1],
                f"{xs[-1] / xs[0]:.3f}"]

    allt = [t["total"] for t in ticks]
    steady = [t["total"] for t in ticks if not t["name"].endswith(".k0")]
    rows = [stats_row("all measured ticks", allt), stats_row("without the start tick (k = 0)", steady)]
    for key, _, label in STAGES + [("glue", (), "rest of fw_ctrl_tick")]:
        rows.append(stats_row(f"  stage: {label}", [t["stages"][key] for t in ticks]))
    doc.table(["instructions", "ticks", "min", "median", "mean", "max", "max/min"], rows)

    by = collections.defaultdict(list)
    for t in ticks:
        by[("mode", t["info"].get("mode", "?"))].append(t["total"])
        by[("sweeps", t["info"].get("sweeps", "?"))].append(t["total"])
    rows = [stats_row(f"{k} = {v}", xs) for (k, v), xs in sorted(by.items())]
    doc("By supervisor mode after the tick and by the SVD's sweep count:")
    doc()
    doc.table(["ticks with", "n", "min", "median", "mean", "max", "max/min"], rows)

    tmax = max(ticks, key=lambda t: t["total"])
    tmin = min(ticks, key=lambda t: t["total"])
    med_total = statistics.median(allt)
    tmed = min(ticks, key=lambda t: abs(t["total"] - med_total))

    def describe(t):
        i = t["info"]
        return (f"`{t['name']}` (episode.tick) {t['total']} instructions: mode {i.get('from', '?')} -> {i.get('mode', '?')}, "
                f"LSPB phase {i.get('phase', '?')}, SVD sweeps {i.get('sweeps', '?')}, ik_flags {i.get('ik_flags', '?')}, "
                f"d_min {i.get('d_min', '?')} m; stages kin {t['stages']['kin']}, safety {t['stages']['safety']}, "
                f"task {t['stages']['task']}, ik {t['stages']['ik']}, rest {t['stages']['glue']}")
    doc(f"- max: {describe(tmax)}")
    doc(f"- median: {describe(tmed)}")
    doc(f"- min: {describe(tmin)}")
    doc()
    ratio = tmax["total"] / tmin["total"]
    ratio_steady = max(steady) / min(steady) if steady else ratio
    deltas = sorted(((tmax["stages"][k] - tmin["stages"][k], k) for k in ("kin", "safety", "task", "ik", "glue")),
                    reverse=True)
    expl = ", ".join(f"{k} {d:+d}" for d, k in deltas if d != 0)
    doc(f"max/min = {ratio:.3f} over all measured ticks, {ratio_steady:.3f} without the start ticks "
        f"(target <= {TARGETS['insn_ratio']}: {verdict(ratio <= TARGETS['insn_ratio'])}). The max tick differs from "
        f"the min tick by stage: {expl}.")
    if tmax["name"].endswith(".k0"):
        doc("The max path is the start tick of an episode (k = 0): it latches the reference configuration with an "
            "extra `kin_fk` and plans the LSPB move (`ctrl_task_start` -> `traj_lspb_init`, counted in the rest of "
            "`fw_ctrl_tick`) before the regular tick. Among the other ticks the spread comes from the SVD's sweep "
            "count, the LSPB phase (a re-plan on resume), the number of smooth-minimum terms within the cut-off "
            "and which of the five candidates wins in the three witness evaluations.")
    doc()

    doc("Where the instructions go (mean per measured tick; inclusive cost of each direct call):")
    doc()
    rows = []
    for parent in ("fw_ctrl_tick", "safety_step", "safety_dist_query", "safety_dist_capsule_capsule",
                   "ik_step", "step_checked", "ik_svd_thin", "svd_run"):
        for b, v, c in cg["children"].get(parent, [])[:8]:
            if v >= 0.005 * med_total:
                rows.append([parent, b, f"{c:.1f}", f"{v:.0f}", f"{100.0 * v / med_total:.1f} %"])
    doc.table(["caller", "callee", "calls per tick", "instructions per tick", "share of the median tick"], rows)
    doc("Top functions by their own (exclusive) instructions, mean per tick:")
    doc()
    doc.table(["function", "instructions per tick", "share"],
              [[f, f"{v:.0f}", f"{100.0 * v / med_total:.1f} %"] for f, v in cg["excl"][:12]])
    return {"min": tmin["total"], "max": tmax["total"], "median": med_total, "ratio": ratio,
            "ratio_steady": ratio_steady, "tmax": tmax, "tmin": tmin, "cg": cg, "totals": allt,
            "steady": steady, "stage_median": {k: statistics.median([t["stages"][k] for t in ticks])
                                               for k in ("kin", "safety", "task", "ik", "glue")}}


def read_counts(raw_path):
    counts = []
    try:
        with open(raw_path) as f:
            for line in f:
                m = re.match(r"^tick (\d+): (\d+) instructions", line)
                if m:
                    counts.append((int(m.group(1)), int(m.group(2))))
    except OSError:
        pass
    return counts


def section_target(doc, tg, raw_path, tga, raw_adv_path):
    doc("## 4. Instructions per tick of the target build under emulation")
    doc()
    status = tg.get("status", "not_measured")
    if status != "measured":
        doc(f"not measured: {tg.get('reason', 'the target helper has no instruction-count entry')}")
        doc()
        return None
    counts = read_counts(raw_path)
    if not counts:
        doc(f"not measured: the count script printed no per-tick counts ({tg.get('method')})")
        doc()
        return None
    doc(f"Method: `{tg.get('method')}`: the Cortex-M7 float build (`-Os`, fpv5-sp-d16, mk/target.mk) under "
        "QEMU, exact count of the instructions executed inside the tick body per tick (the target helper's "
        f"script). Its line: `{tg.get('summary', '')}`")
    doc()
    doc("What the count covers: `cm_tick_body` (`firmware/port/cortex-m/cm_tick.c`) = the synthetic person's frame "
        "(30 Hz: a new frame every 33rd tick), `fw_ctrl_tick` for S4 at 1 ms from the Franka ready pose, and the "
        "kinematic plant step; on tick 0 it also (re)initialises the controller (`cm_tick_init` -> `fw_ctrl_init`) "
        "and the tick latches its start (extra FK, LSPB plan). The person stands far away in these first ticks "
        "(INIT -> HOLD). The adversarial image `build/target/fw-qemu-adv.elf` (mk/bench.mk) links "
        "`bench/cm_tick_adv.c` instead: the same controller from the same pose with the person of section 1b "
        "wrapped around it (every proxy within 5 cm: 0.5 cm at the ready pose on the host), a new frame on "
        "every tick (1 kHz: every tick validates a frame and rebuilds the capsules), the joints computed once on "
        "tick 0.")
    doc()
    sets = [("regular (cm_tick.c)", counts)]
    adv_counts = read_counts(raw_adv_path) if tga.get("status") == "measured" else []
    if adv_counts:
        sets.append(("adversarial (cm_tick_adv.c)", adv_counts))
    rows = []
    for label, cs in sets:
        xs = sorted(c for _, c in cs)
        steady = [c for k, c in cs if k > 0]
        t0 = [c for k, c in cs if k == 0]
        rows.append([label, len(xs), min(steady), f"{statistics.median(steady):.0f}", max(steady),
                     t0[0] if t0 else "", f"{max(steady) / TARGETS['target_mhz']:.1f} us"])
    doc.table(["image", "ticks", "min (without tick 0)", "median", "max (without tick 0)", "tick 0 (init + start)",
               f"max at {TARGETS['target_mhz']:.0f} MHz, CPI = 1 (estimate)"], rows)
    if tga.get("status") != "measured":
        doc(f"adversarial image not measured: {tga.get('reason', '?')}")
        doc()
    steady_all = [c for _, cs in sets for k, c in cs if k > 0]
    n = max(steady_all)
    lo = min(steady_all)
    t0_all = [c for _, cs in sets for k, c in cs if k == 0]
    doc(f"Against the 75,000 target (regular ticks of both images, worst case included): max {n} = "
        f"{n / TARGETS['target_insns']:.2f}x the target: {verdict(n <= TARGETS['target_insns'])}; max/min over both "
        f"images {n / lo:.3f}. The time at {TARGETS['target_mhz']:.0f} MHz is an estimate: instructions x an assumed "
        f"CPI of 1 ({n} / {TARGETS['target_mhz']:.0f} MHz = {n / TARGETS['target_mhz']:.1f} us of the 1000 us "
        "period); the real Cortex-M7 dual-issues some pairs and stalls on flash wait states, divisions (VDIV, 14 "
        "cycles) and square roots (VSQRT, 14 cycles), which QEMU does not model. Tick 0 (controller "
        f"initialisation + the start of the move, once per run) takes {max(t0_all)}.")
    doc()
    return {"n": n, "full": True, "min": lo, "t0": max(t0_all), "adv": bool(adv_counts),
            "reg_max": max(c for k, c in counts if k > 0),
            "adv_max": max(c for k, c in adv_counts if k > 0) if adv_counts else None}


def section_query(doc, q):
    doc("## 2b. The capsule-capsule distance against FCL, and the query alone")
    doc()
    if not q:
        doc("not measured: bench_query wrote nothing")
        doc()
        return None
    doc(f"Method: `bench/bench_query.cpp`, one process pinned to CPU {q.get('pinned_cpu')}: {q.get('pairs')} capsule "
        f"pairs = {q.get('scenes')} seeded random scenes of 14 robot x 9 human capsules (segments 0.05-0.5 m in a "
        "2 m cube, radii 0.03-0.15 m). The same pairs, in the same run, interleaved scene by scene over "
        f"{q.get('reps')} rounds: the firmware's query (`safety_dist_query` on the scene, per pair = its time / 126: "
        "everything the query does, the witnesses of the group minima and the smooth minima included); the "
        "query's per-pair distance alone, `safety_dist_capsule_lanes` (one robot capsule against the scene's 9 human "
        "capsules per call, their packing and validation included, distance only like `fcl::distance` without nearest "
        "points); the firmware's single-pair routine `safety_dist_capsule_capsule` (five candidates and witnesses, what the "
        f"query keeps for the minima); FCL {q.get('fcl_version')} (Debian libfcl-dev, what MoveIt uses): "
        "`fcl::distance` on two `CollisionObjectd` holding `fcl::Capsuled` (built once; the call timed, its "
        "result cleared), `DistanceRequestd` with `GST_LIBCCD` and with `GST_INDEP`, without and with nearest "
        "points. Times per pair, median over the scenes and rounds.")
    doc()
    base = num(q, "pair_query_ns.median")
    rows = []
    for key, label in (("pair_query_ns", "firmware: the query, per pair"),
                       ("pair_lanes_ns", "firmware: safety_dist_capsule_lanes (the query's distance alone, 9 per call)"),
                       ("pair_single_ns", "firmware: safety_dist_capsule_capsule (with witnesses)"),
                       ("pair_fcl_libccd_ns", "FCL fcl::distance, GST_LIBCCD"),
                       ("pair_fcl_indep_ns", "FCL fcl::distance, GST_INDEP"),
                       ("pair_fcl_libccd_points_ns", "FCL, GST_LIBCCD, nearest points"),
                       ("pair_fcl_indep_points_ns", "FCL, GST_INDEP, nearest points")):
        med = num(q, f"{key}.median")
        if med is None:
            rows.append([label, "not measured", "", "", ""])
            continue
        rows.append([label, f"{med:.1f}", f"{num(q, key + '.p99', 0):.1f}", f"{num(q, key + '.min', 0):.1f}",
                     f"{med / base:.1f}x" if (med and base) else ""])
    doc.table(["per capsule pair (ns)", "median", "p99", "min", "time / the query's"], rows)
    doc(f"Agreement on the {q.get('separated_pairs')} pairs that do not overlap: max |d_FCL - d_firmware| = "
        f"{q.get('fcl_libccd.max_abs_diff')} m (GST_LIBCCD), {q.get('fcl_indep.max_abs_diff')} m (GST_INDEP); the "
        f"query's minimum equals the pair-by-pair minimum to {q.get('query_vs_pairs.max_abs_diff')} m and "
        f"`safety_dist_capsule_lanes` the single-pair routine to {q.get('lanes_vs_pairs.max_abs_diff')} m.")
    doc()
    doc(f"The whole query per call ({q.get('query_calls')} calls each, interleaved): random postures with a person in "
        f"front of the table (112 pairs) {us(num(q, 'query_s4_ns.median'))} us median "
        f"(p99 {us(num(q, 'query_s4_ns.p99'))}); the adversarial set ({q.get('query_adv.pairs')} pairs, every proxy "
        f"within 5 cm of a human volume on {q.get('query_adv.covered')} of {q.get('query_calls')} draws, worst "
        f"{q.get('query_adv.worst_cover_m')} m) {us(num(q, 'query_adv_ns.median'))} us median "
        f"(p99 {us(num(q, 'query_adv_ns.p99'))}). The query has no broad phase: its work is the same for both.")
    doc()
    r = {}
    for s in ("libccd", "indep"):
        f = num(q, f"pair_fcl_{s}_ns.median")
        r[s] = (f / base) if (f and base) else None
    return {"ratio": r, "pair_ns": base, "single_ns": num(q, "pair_single_ns.median"),
            "lanes_ns": num(q, "pair_lanes_ns.median"),
            "fcl_ns": {s: num(q, f"pair_fcl_{s}_ns.median") for s in ("libccd", "indep")},
            "query_s4_ns": num(q, "query_s4_ns.median"), "query_adv_ns": num(q, "query_adv_ns.median")}


def section_before_after(doc, base, host, adv, ins, ins_adv, tgt, eig, q, hs):
    doc("## 6. Before and after (issue 15)")
    doc()
    if not base:
        doc("not available: bench/baseline_main.json is missing")
        doc()
        return
    doc(f"Before: {base['source']}. After: this run. Host times are medians; instructions are callgrind "
        "medians per stage (x86-64) and the target's regular-tick maximum.")
    doc()
    rows = []

    def row(label, b, a, unit, fmt="{:.2f}", higher_better=False):
        if a is None:
            rows.append([label, fmt.format(b) if b is not None else "", "not measured", unit, ""])
        elif b is None:
            rows.append([label, "(not measured before)", fmt.format(a), unit, ""])
        elif higher_better:
            rows.append([label, fmt.format(b), fmt.format(a), unit, f"{a / b:.1f}x better" if b else ""])
        else:
            rows.append([label, fmt.format(b), fmt.format(a), unit, f"{b / a:.1f}x less" if a else ""])
    hs_med = host.get("stage_medians", {}) if host else {}
    row("host full tick (S4)", base["host_full_median_us"], host["median"] / 1000.0 if host else None, "us")
    row("host full tick, adversarial set", None, adv["median"] / 1000.0 if adv else None, "us")
    row("host per-tick min-of-two p99.9", base["host_filtered_p999_us"], host["fp999"] / 1000.0 if host else None, "us")
    for k in ("kin", "safety", "task", "ik"):
        row(f"host stage {k}", base["host_stage_median_us"][k], (hs_med.get(k) or 0) / 1000.0 if host else None, "us")
    row("callgrind tick (S4)", base["cg_median_total"], ins["median"] if ins else None, "instr", "{:.0f}")
    for k in ("kin", "safety", "task", "ik", "glue"):
        row(f"callgrind stage {k}", base["cg_stage_median"][k], ins["stage_median"][k] if ins else None, "instr", "{:.0f}")
    if ins:
        from report_util import child_cost
        qv, _ = child_cost(ins["cg"], "safety_step", "safety_dist_query")
        sv, _ = child_cost(ins["cg"], "step_checked", "ik_svd_thin")
        pv, _ = child_cost(ins["cg"], "safety_step", "safety_proxies_pose")
        row("  of which safety_dist_query (mean)", base["cg_query_mean"], qv, "instr", "{:.0f}")
        row("  of which the SVD (ik_svd -> ik_svd_thin, mean)", base["cg_ik_svd_mean"], sv, "instr", "{:.0f}")
        row("  of which safety_proxies_pose (mean)", base["cg_proxies_pose_mean"], pv, "instr", "{:.0f}")
    row("callgrind tick, adversarial set", None, ins_adv["median"] if ins_adv else None, "instr", "{:.0f}")
    row("target tick, regular max", base["target_regular_max"], tgt.get("reg_max") if tgt else None, "instr", "{:.0f}")
    row("target tick, adversarial max", None, tgt.get("adv_max") if tgt else None, "instr", "{:.0f}")
    row("Eigen / firmware, 3x7", base["eigen_ratio_3x7"], eig["r3"] if eig else None, "x", higher_better=True)
    row("Eigen / firmware, 6x7", base["eigen_ratio_6x7"], eig["r6"] if eig else None, "x", higher_better=True)
    row("capsule pair, firmware (single routine before, the query after)", base["pair_fw_ns"],
        q["pair_ns"] if q else None, "ns", "{:.0f}")
    row("capsule pair, FCL", base["pair_fcl_ns"], q["fcl_ns"]["libccd"] if q else None, "ns", "{:.0f}")
    row("lockstep real-time factor", base["rtf"], num(hs, "rtf"), "x", higher_better=True)
    doc.table(["", "before", "after", "unit", "change"], rows)
    cal = ""
    if q and q["fcl_ns"]["libccd"]:
        cal = (f" FCL's own time per pair went from {base['pair_fcl_ns']} to {q['fcl_ns']['libccd']:.0f} ns between the "
               "two runs without any change to it: that factor is the machine (CPU clock, load, cache state), not "
               "the firmware, and applies roughly to every time in the table.")
    doc(f"({base['pair_note']}.){cal} The instruction counts do not depend on the machine.")
    doc()


def section_hostsim(doc, hs):
    doc("## 5. Host-in-the-loop lockstep real-time factor")
    doc()
    if hs.get("status") == "measured":
        if hs.get("method") == "bench/hostsim_lockstep.sh":
            doc("Method: `bench/hostsim_lockstep.sh`: the host-in-the-loop pair of `make run` "
                "(`scripts/run_scenario.sh`), hostsim `--lockstep` (ODE world, Panda from data/panda.urdf, the "
                "person from the scenario's trace) with `fw_host` (the firmware as an LCM process, virtual HAL) as the "
                "commander, on loopback LCM, without lcm-logger and the report. Lockstep: step k runs only once "
                "fw_host's PANDA_COMMAND for step k has arrived, so the factor covers the whole loop (ODE step, LCM "
                f"both ways, decode/encode, the firmware tick). Setup: {hs.get('setup', '?')}.")
        else:
            doc(f"Method: `{hs.get('method')}` (hostsim's bench entry).")
        doc()
        doc(f"**Real-time factor {hs.get('rtf')}** (simulated time / wall time; > 1 is faster than real time). "
            f"hostsim's closing line: `{hs.get('line', '')}`")
    else:
        doc(f"not measured: {hs.get('reason', 'no hostsim bench entry')}")
    doc()



#!/usr/bin/env python3
"""target_stack.py - worst-case stack depth of the target build from its call graph.

    scripts/target_stack.py --elf ELF --ci DIR [DIR...] --root FN [--isr FN] [--objdump TOOL]

Inputs (all produced by the build, mk/target.mk):
  *.ci   gcc -fcallgraph-info=su, one per object: every function the object defines, with its
         frame size as -fstack-usage computes it ("N bytes (static)"), and every call it makes
         (edges), including calls gcc itself emits (memcpy, __aeabi_* helpers) and indirect
         calls (target "__indirect_call").
  ELF    the linked image: functions that come from libgcc / newlib (no .ci) are measured from
         their disassembly (arm-none-eabi-objdump -d): the sum of every stack decrement in the
         function (push/stmdb/vpush/sub sp/str ..[sp, #-n]!), an upper bound of its frame, and
         its calls (bl, and b/b.w to another function = a tail call).
Result: the maximum over all call paths from --root of the sum of the frames on the path.
A tail call (b.w) reuses the caller's frame in reality; adding it anyway is conservative.

Errors (exit status 1, every one listed): recursion (a cycle reachable from the root), an
indirect call reachable from the root (function pointers are banned in the tick path: docs/DESIGN.md
§4), a dynamic (-fstack-usage "dynamic", e.g. alloca/VLA) frame, a function found
neither in a .ci file nor in the ELF.

--isr FN adds one preemption by the exception handler FN to the root's worst case: the
exception entry pushes the extended frame (ARMv7-M ARM B1.5.6/B1.5.7: 8 core words + 18 FP
words with the FPU in use = 104 bytes, plus up to 4 bytes of alignment padding = 108), then
the handler's own worst path. Only SysTick is enabled on this port, so one level is the whole
nesting.
"""
import argparse
import glob
import os
import re
import subprocess
import sys

EXC_FRAME_FP = 26 * 4 + 4  # extended frame (FP context) + alignment padding [bytes]

NODE = re.compile(r'^node: \{ title: "([^"]+)" label: "([^"]*)"')
EDGE = re.compile(r'^edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"')
FRAME = re.compile(r"(\d+) bytes \(([a-z,]+)\)")
INDIRECT = "__indirect_call"


class Graph:
    """Functions (key -> frame, qualifier, origin) and calls (key -> [keys])."""

    def __init__(self):
        self.frame = {}
        self.qual = {}
        self.origin = {}
        self.calls = {}
        self.display = {}
        self.errors = []


def read_ci_files(dirs):
    files = []
    for d in dirs:
        files += sorted(glob.glob(os.path.join(d, "**", "*.ci"), recursive=True))
    return files


def read_su(path):
    """{"file:line:col:name": (bytes, qualifier)} of one -fstack-usage file."""
    su = {}
    with open(path, encoding="utf-8", errors="replace") as f:
        for line in f:
            parts = line.rstrip("\n").split("\t")
            if len(parts) == 3:
                su[parts[0]] = (int(parts[1]), parts[2])
    return su


def load_ci(graph, files):
    """Defined functions and their calls from the .ci files, frames from the .su files beside
    them (the .ci label repeats the frame; the two must agree). A static function's title is
    "file:name" (also in the edges that call it), so equal static names never collide."""
    for path in files:
        su_path = path[:-3] + ".su"
        if not os.path.exists(su_path):
            graph.errors.append(f"{su_path} missing (build with -fstack-usage)")
            su = {}
        else:
            su = read_su(su_path)
        with open(path, encoding="utf-8", errors="replace") as f:
            for line in f:
                m = NODE.match(line)
                if m:
                    title, label = m.groups()
                    fr = FRAME.search(label)
                    if fr is None:
                        continue  # a declaration: defined elsewhere or a library/builtin function
                    if title in graph.frame:
                        graph.errors.append(f"{title} is defined in two objects ({graph.origin[title]}, {path})")
                    fields = label.split("\\n")
                    name, where = fields[0], fields[1] if len(fields) > 1 else ""
                    frame, qual = su.get(f"{where}:{name}", (None, None))
                    if frame is None:
                        graph.errors.append(f"{name} ({where}) has no entry in {su_path}")
                        frame, qual = int(fr.group(1)), fr.group(2)
                    elif frame != int(fr.group(1)):
                        graph.errors.append(f"{name}: {su_path} says {frame} bytes, {path} {fr.group(1)}")
                    graph.frame[title] = frame
                    graph.qual[title] = qual
                    graph.origin[title] = path
                    graph.calls.setdefault(title, [])
                    graph.display[title] = name
                    continue
                m = EDGE.match(line)
                if m:
                    graph.calls.setdefault(m.group(1), []).append(m.group(2))
    return graph


def disassemble(objdump, elf):
    """name -> list of (mnemonic, operands) of every function in elf."""
    out = subprocess.run([objdump, "-d", "--no-show-raw-insn", elf], check=True,
                         capture_output=True, text=True).stdout
    funcs = {}
    cur = None
    head = re.compile(r"^([0-9a-f]+) <([^>]+)>:$")
    insn = re.compile(r"^\s+[0-9a-f]+:\s+(\S+)\s*(.*)$")
    for line in out.splitlines():
        m = head.match(line)
        if m:
            cur = m.group(2)
            funcs[cur] = []
            continue
        m = insn.match(line)
        if m and cur is not None:
            funcs[cur].append((m.group(1), m.group(2).split(";")[0].strip()))
    return funcs


def reglist_bytes(ops):
    """Bytes pushed by a register list "{r4, r5, lr}" / "{d8-d15}" / "{s16-s17}"."""
    m = re.search(r"\{([^}]*)\}", ops)
    if m is None:
        return 0
    total = 0
    for item in m.group(1).split(","):
        item = item.strip()
        size = 8 if item.startswith("d") else 4
        r = re.match(r"[a-z]+(\d+)-[a-z]+(\d+)", item)
        count = (int(r.group(2)) - int(r.group(1)) + 1) if r else 1
        total += size * count
    return total


def measure_asm(insns):
    """(frame upper bound, callees, indirect?) of one disassembled function."""
    frame = 0
    callees = []
    indirect = False
    for mn, ops in insns:
        base = mn.split(".")[0]
        if base in ("push", "vpush") or (base == "stmdb" and ops.startswith("sp!")) or \
                (base == "vstmdb" and ops.startswith("sp!")):
            frame += reglist_bytes(ops)
        elif base in ("sub", "subw") and re.match(r"sp,\s*(sp,\s*)?#", ops):
            frame += int(re.search(r"#(\d+)", ops).group(1))
        elif base in ("str", "strd") and re.search(r"\[sp, #-(\d+)\]!", ops):
            frame += int(re.search(r"\[sp, #-(\d+)\]!", ops).group(1))
        if base in ("bl", "b", "blx") and "<" in ops:
            target = re.search(r"<([^>+]+)(\+0x[0-9a-f]+)?>", ops)
            if target and not target.group(2):
                callees.append((base, target.group(1)))
        elif base in ("blx", "bx") and re.match(r"r\d+$|ip$", ops):
            indirect = True
    return frame, callees, indirect


def add_library_functions(graph, objdump, elf):
    """Frames and calls of functions that appear only as call targets (libgcc, newlib)."""
    funcs = disassemble(objdump, elf)
    todo = [t for ts in list(graph.calls.values()) for t in ts]
    while todo:
        name = todo.pop()
        if name in graph.frame or name == INDIRECT or ":" in name:
            continue
        if name not in funcs:
            continue  # reported by the walk if it is reachable
        frame, callees, indirect = measure_asm(funcs[name])
        graph.frame[name] = frame
        graph.qual[name] = "disassembly"
        graph.origin[name] = elf
        graph.display[name] = name
        graph.calls[name] = [c for kind, c in callees if kind != "b" or c != name]
        if indirect:
            graph.calls[name].append(INDIRECT)
        todo += graph.calls[name]
    return graph


def worst(graph, root):
    """(bytes, path) of the deepest path from root; errors appended to graph.errors."""
    memo = {}
    state = {}  # 1 = on the current path, 2 = done

    def visit(key, path):
        if key in memo:
            return memo[key]
        if state.get(key) == 1:
            cyc = path[path.index(key):] + [key]
            graph.errors.append("recursion: " + " -> ".join(graph.display.get(k, k) for k in cyc))
            return (0, [])
        if key == INDIRECT:
            graph.errors.append(f"indirect call (function pointer) in {graph.display.get(path[-1], path[-1])}")
            return (0, [])
        if key not in graph.frame:
            graph.errors.append(f"no stack information for {key} (called from {graph.display.get(path[-1], path[-1])})")
            return (0, [])
        if graph.qual[key] == "dynamic":
            graph.errors.append(f"unbounded dynamic stack frame in {graph.display[key]}")
        state[key] = 1
        best = (0, [])
        for t in graph.calls.get(key, []):
            sub = visit(t, path + [key])
            if sub[0] > best[0]:
                best = sub
        state[key] = 2
        memo[key] = (graph.frame[key] + best[0], [key] + best[1])
        return memo[key]

    total, path = visit(root, [])
    return total, path, memo


def analyse(elf, ci_dirs, root, isr=None, objdump="arm-none-eabi-objdump"):
    """dict with the worst path of root (and of the ISR) and the errors found."""
    graph = Graph()
    files = read_ci_files(ci_dirs)
    if not files:
        graph.errors.append(f"no .ci files under {' '.join(ci_dirs)} (build with -fcallgraph-info=su)")
        return {"errors": graph.errors}
    load_ci(graph, files)
    add_library_functions(graph, objdump, elf)
    result = {"errors": graph.errors}
    if root not in graph.frame:
        graph.errors.append(f"root function {root} not found in the call graph")
        return result
    total, path, memo = worst(graph, root)
    result["root"] = root
    result["root_bytes"] = total
    result["root_path"] = [(graph.display.get(k, k), graph.frame[k], graph.qual[k]) for k in path]
    result["total"] = total
    result["reachable"] = sorted(((graph.display.get(k, k), graph.frame[k], graph.qual[k], v[0])
                                  for k, v in memo.items()), key=lambda e: -e[3])
    if isr:
        if isr not in graph.frame:
            graph.errors.append(f"exception handler {isr} not found in the call graph")
            return result
        itotal, ipath, _ = worst(graph, isr)
        result["isr"] = isr
        result["isr_bytes"] = itotal
        result["isr_path"] = [(graph.display.get(k, k), graph.frame[k], graph.qual[k]) for k in ipath]
        result["exc_frame"] = EXC_FRAME_FP
        result["total"] = total + EXC_FRAME_FP + itotal
    return result


def format_path(path):
    return " -> ".join(f"{name} ({frame}{'' if qual == 'static' else ', ' + qual})" for name, frame, qual in path)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--elf", required=True)
    ap.add_argument("--ci", nargs="+", required=True, help="directories searched for *.ci")
    ap.add_argument("--root", required=True)
    ap.add_argument("--isr")
    ap.add_argument("--objdump", default="arm-none-eabi-objdump")
    ap.add_argument("--list", action="store_true", help="print every function reachable from the root")
    args = ap.parse_args()
    r = analyse(args.elf, args.ci, args.root, args.isr, args.objdump)
    for name, frame, qual, depth in r.get("reachable", []) if args.list else []:
        print(f"  {name:<40} frame {frame:>5} B ({qual}), worst from here {depth} B")
    if "root_path" in r:
        print(f"worst stack from {r['root']}: {r['root_bytes']} bytes: {format_path(r['root_path'])}")
    if "isr_path" in r:
        print(f"  + exception frame {r['exc_frame']} + {r['isr']}: {r['isr_bytes']} bytes: {format_path(r['isr_path'])}")
        print(f"  = {r['total']} bytes")
    for e in r["errors"]:
        print(f"target_stack: error: {e}", file=sys.stderr)
    sys.exit(1 if r["errors"] else 0)


if __name__ == "__main__":
    main()

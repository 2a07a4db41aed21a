#!/usr/bin/env python3
"""assurance/spin/pml2c.py MODEL.pml > sup_model_gen.h - the model's transition function in C.

Translates the inline sup_step of the Promela model (between "BEGIN sup_step" and "END sup_step")
line by line into a C function over a struct of the model's variables, for the conformance test
(tests/safety/test_sup_conformance.c). The inline is kept to a subset whose meaning is the same in
both languages, and anything outside it is an error, not a guess:
  - "if" / ":: (guard) -> stmts" / ":: else -> stmts" / "fi;" with exactly one guarded branch and
    one else branch (so Promela's choice among true guards never arises: one guard, or its else);
  - assignments "x = expr;", "skip;", conditional expressions "(c -> a : b)" (C's "c ? a : b");
  - comments, and "#ifdef NAME / #else / #endif" (the #else side is kept: the BROKEN_* variants
    exist only for make verify).
Every model variable named in the inline becomes m->name."""
import re
import sys

VARS = ["mode", "cause", "fcause", "tim", "rel", "cc", "clean", "ovr", "acked", "ackp", "c_cont",
        "c_ackreq", "i_stop", "i_clear", "i_caution", "i_cclear", "i_dc", "i_neg_rs", "i_neg_rc",
        "i_internal", "i_target", "i_ik", "i_overrun", "i_ack", "from", "o_cause", "o_task", "f",
        "to", "why", "edge", "since", "guard"]
CONSTS = ["T_REL", "T_CAU", "T_REC", "T_FC", "T_RST", "T_RELMAX", "OVR_FAULT"]


def fail(no, msg):
    sys.exit("pml2c.py: line %d: %s" % (no, msg))


def expr(text, no):
    """A Promela expression or statement list -> C."""
    t = re.sub(r"/\*.*?\*/", "", text).strip()
    # conditional expressions: "(c -> a : b)" -> "(c ? a : b)"
    t = t.replace("->", "?")
    if re.search(r"\b(do|od|goto|atomic|d_step|run|printf|len|select)\b", t):
        fail(no, "outside the subset: " + text)
    t = re.sub(r"\bskip\b", "", t)
    t = re.sub(r"\btrue\b", "1", t)
    t = re.sub(r"\bfalse\b", "0", t)
    for v in VARS:
        t = re.sub(r"(?<![\w.>])%s\b" % v, "m->" + v, t)
    return t


def branch(s, no):
    """":: else -> rest" or ":: (guard) -> rest" (the guard's parentheses balanced) -> (guard, rest)."""
    if not s.startswith("::"):
        return None
    t = s[2:].strip()
    if t.startswith("else"):
        g, t = "else", t[4:].strip()
    elif t.startswith("("):
        level = 0
        for i, ch in enumerate(t):
            level += (ch == "(") - (ch == ")")
            if level == 0:
                break
        if level != 0:
            fail(no, "unbalanced guard")
        g, t = t[:i + 1], t[i + 1:].strip()
    else:
        fail(no, "a guard must be parenthesised")
    if not t.startswith("->"):
        fail(no, "a guard is followed by ->")
    return g, t[2:].strip()


def main():
    lines = open(sys.argv[1], encoding="utf-8").read().splitlines()
    try:
        start = next(i for i, l in enumerate(lines) if "BEGIN sup_step" in l)
        end = next(i for i, l in enumerate(lines) if "END sup_step" in l)
    except StopIteration:
        sys.exit("pml2c.py: no BEGIN/END sup_step markers")
    out = []
    stack = []       # per open if: number of branches seen
    skip_pp = []     # preprocessor: True while inside a dropped #ifdef side
    depth = 1
    body = lines[start + 1:end]
    # drop "inline sup_step()" and its braces
    while body and not body[0].strip().startswith("{"):
        body.pop(0)
    body = body[1:]
    while body and body[-1].strip() != "}":
        body.pop()
    body = body[:-1]
    for k, raw in enumerate(body, start + 2):
        s = raw.strip()
        if s.startswith("#ifdef"):
            skip_pp.append(True)
            continue
        if s.startswith("#else"):
            skip_pp[-1] = False
            continue
        if s.startswith("#endif"):
            skip_pp.pop()
            continue
        if any(skip_pp):
            continue
        s = re.sub(r"/\*.*?\*/", "", s).strip()
        if not s:
            continue
        ind = "    " * depth
        if s == "if":
            stack.append(0)
            continue
        if s in ("fi;", "fi"):
            if not stack or stack.pop() != 2:
                fail(k, "an if needs exactly one guarded branch and one else")
            depth -= 1
            out.append("    " * depth + "}")
            continue
        m = branch(s, k)
        if m:
            if not stack:
                fail(k, ":: outside an if")
            stack[-1] += 1
            guard, rest = m
            if stack[-1] == 1:
                if guard == "else":
                    fail(k, "the first branch must be guarded")
                out.append(ind + "if (%s) {" % expr(guard, k))
                depth += 1
            elif stack[-1] == 2:
                if guard != "else":
                    fail(k, "the second branch must be else")
                depth -= 1
                out.append("    " * depth + "} else {")
                depth += 1
            else:
                fail(k, "more than two branches")
            if rest:
                out.append("    " * depth + expr(rest, k))
            continue
        out.append(ind + expr(s, k))
    if stack:
        fail(end, "unclosed if")
    print("/* generated by assurance/spin/pml2c.py from assurance/spin/supervisor.pml: do not edit */")
    print("#ifndef SUP_MODEL_GEN_H\n#define SUP_MODEL_GEN_H\n#include <stdint.h>")
    print("typedef struct {\n" + "".join("    int32_t %s;\n" % v for v in VARS) + "} sup_model_t;")
    print("static void sup_model_step(sup_model_t *m)\n{")
    print("\n".join(out))
    print("}\n#endif")


if __name__ == "__main__":
    main()

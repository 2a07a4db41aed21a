"""JSON Schemas of the LCM types, from their definitions (lcmtypes/*.lcm): one schema per type,
every field with its JSON type, fixed array sizes and the comment of the .lcm file as its
description ("[unit] meaning", SI units as the definitions state them).

Numbers that are NaN or infinite in a message are null in JSON (JSON has no NaN): a double field
is {"type": ["number", "null"]}. A field without its own comment shares the comment above it
(the .lcm files document consecutive fields together, e.g. the two witness points).
"""

import glob
import os
import re

from viz.fwgeom import ROOT

LCM_DIR = os.path.join(ROOT, "lcmtypes")
INTEGERS = {"int8_t", "int16_t", "int32_t", "int64_t"}
NUMBERS = {"float", "double"}
FIELD = re.compile(r"^\s*([A-Za-z_][\w.]*)\s+([A-Za-z_]\w*)\s*((?:\[[^\]]+\]\s*)*);")


def _leaf(t):
    if t in INTEGERS:
        return {"type": "integer"}
    if t in NUMBERS:
        return {"type": ["number", "null"]}
    if t == "string":
        return {"type": "string"}
    if t == "boolean":
        return {"type": "boolean"}
    if t == "byte":
        return {"type": "string", "contentEncoding": "base16"}
    raise ValueError(f"LCM type {t}: no JSON mapping (nested structs are not used by this project)")


def _schema_of(t, dims):
    s = _leaf(t)
    if t == "byte" and dims:
        return s  # a byte array is one hex string (tools/spy/lcmtypes_table.to_plain)
    for d in reversed(dims):
        a = {"type": "array", "items": s}
        if d.isdigit():
            a["minItems"] = a["maxItems"] = int(d)
        else:
            a["$comment"] = f"length = {d}"
        s = a
    return s


def _describe(lines):
    """A field's description from its comment block: section rulers ('---- time ----') dropped, and
    from the last line that starts with a unit ('[m] ...') on, when there is one."""
    lines = [x for x in lines if not x.startswith("----")]
    starts = [i for i, x in enumerate(lines) if x.startswith("[")]
    return " ".join(lines[starts[-1]:] if starts else lines)


def parse(path):
    """(type name 'package.struct', [(field, lcm type, dims, description)])."""
    with open(path, encoding="utf-8") as f:
        lines = f.read().splitlines()
    package, name, fields = "", None, []
    comment, desc, in_const = [], "", False
    for line in lines:
        s = line.strip()
        if in_const:
            in_const = not s.endswith(";")
            continue
        if s.startswith("package "):
            package = s.split()[1].rstrip(";")
            continue
        if s.startswith("//"):
            comment.append(s[2:].strip())
            continue
        if comment:
            desc = _describe(comment)
            comment = []
        if name is None:
            m = re.match(r"struct\s+(\w+)", s)
            if m:
                name = m.group(1)
            desc = ""
            continue
        if not s:
            desc = ""
            continue
        if s.startswith("const "):
            in_const = not s.endswith(";")
            desc = ""
            continue
        m = FIELD.match(s)
        if m:
            dims = re.findall(r"\[\s*([^\]\s]+)\s*\]", m.group(3))
            fields.append((m.group(2), m.group(1), dims, desc))
    if name is None:
        raise ValueError(f"{path}: no struct")
    return f"{package}.{name}", fields


def struct_comment(path):
    """The comment block before `struct` (the type's documentation)."""
    out = []
    with open(path, encoding="utf-8") as f:
        for line in f:
            s = line.strip()
            if s.startswith("struct"):
                break
            if s.startswith("//"):
                out.append(s[2:].strip())
    return " ".join(out)


def json_schema(path):
    """(type name, JSON Schema dict) of one .lcm file."""
    tname, fields = parse(path)
    props = {}
    for fname, t, dims, desc in fields:
        p = _schema_of(t, dims)
        p["description"] = desc
        p["x-lcm-type"] = t + "".join(f"[{d}]" for d in dims)
        props[fname] = p
    return tname, {"$schema": "https://json-schema.org/draft/2020-12/schema", "title": tname,
                   "description": struct_comment(path), "type": "object", "properties": props,
                   "required": [f[0] for f in fields]}


def all_schemas(lcm_dir=LCM_DIR):
    """{type name: JSON Schema} of every lcmtypes/*.lcm."""
    out = {}
    for p in sorted(glob.glob(os.path.join(lcm_dir, "*.lcm"))):
        n, s = json_schema(p)
        out[n] = s
    return out

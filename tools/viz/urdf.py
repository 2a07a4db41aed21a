"""The Panda's links and their visual (or collision) geometry from data/panda.urdf: per link, a
list of (kind, size, T_L_G) with kind 'sphere' (radius), 'cylinder' (radius, length; URDF axis z),
or 'box' (x, y, z), and T_L_G the 4x4 pose of the shape in the link frame (URDF origin xyz rpy)."""

import math
import os
import xml.etree.ElementTree as ET

import numpy as np

from .fwgeom import ROOT

URDF = os.path.join(ROOT, "data", "panda.urdf")
# URDF link name -> index of fwcli's links_W (0 base = panda_link0, 1..7, 8 flange)
LINKS = tuple(f"panda_link{i}" for i in range(8)) + ("panda_flange",)


def rpy_matrix(r, p, y):
    """R = Rz(y) Ry(p) Rx(r) (URDF fixed-axis roll, pitch, yaw)."""
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def _origin(el):
    T = np.eye(4)
    o = el.find("origin")
    if o is not None:
        T[:3, 3] = [float(x) for x in o.get("xyz", "0 0 0").split()]
        T[:3, :3] = rpy_matrix(*[float(x) for x in o.get("rpy", "0 0 0").split()])
    return T


def link_shapes(path=URDF, which="visual"):
    """{link index: [(kind, size, T_L_G)]} for the links in LINKS."""
    root = ET.parse(path).getroot()
    out = {}
    for link in root.findall("link"):
        name = link.get("name")
        if name not in LINKS:
            continue
        shapes = []
        for v in link.findall(which):
            g = v.find("geometry")
            if g is None or len(g) == 0:
                continue
            s = g[0]
            if s.tag == "sphere":
                shapes.append(("sphere", (float(s.get("radius")),), _origin(v)))
            elif s.tag == "cylinder":
                shapes.append(("cylinder", (float(s.get("radius")), float(s.get("length"))), _origin(v)))
            elif s.tag == "box":
                shapes.append(("box", tuple(float(x) for x in s.get("size").split()), _origin(v)))
            else:
                raise ValueError(f"{path}: link {name}: unsupported geometry <{s.tag}>")
        out[LINKS.index(name)] = shapes
    missing = [n for i, n in enumerate(LINKS) if i not in out]
    if missing:
        raise ValueError(f"{path}: no link {', '.join(missing)}")
    return out

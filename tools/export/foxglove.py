"""The /scene channel: foxglove.SceneUpdate messages (JSON) for Foxglove's 3D panel, one per
animation sample of tools/viz (viz/frames.py: the same geometry, from fwcli capsules).

Entities (frame_id "world" = W, z up, metres): table (cube, once), tcp_path (line, once),
robot_links (data/panda.urdf visual shapes posed on the link frames), robot_proxies (the
firmware's proxies, by group colour), human (the firmware's human capsules, coloured by the
supervisor mode; metadata mode), person_truth (SIM_TRUTH's capsules), witness (the segment of
d_raw and the sphere of radius r_stop_eff around its robot end). A capsule is a cylinder (axis z
in Foxglove) between two spheres. The schema below describes the fields written; the name
foxglove.SceneUpdate is what Foxglove recognises.
"""

import numpy as np

from viz import scene

SCHEMA_NAME = "foxglove.SceneUpdate"
_VEC3 = {"type": "object", "properties": {k: {"type": "number"} for k in "xyz"}}
_QUAT = {"type": "object", "properties": {k: {"type": "number"} for k in "xyzw"}}
_POSE = {"type": "object", "description": "[m, -] position and orientation (unit quaternion) in frame_id",
         "properties": {"position": _VEC3, "orientation": _QUAT}}
_COLOR = {"type": "object", "description": "[-] RGBA, each 0..1",
          "properties": {k: {"type": "number"} for k in "rgba"}}
_TIME = {"type": "object", "description": "[s, ns] time since the epoch of the log",
         "properties": {"sec": {"type": "integer"}, "nsec": {"type": "integer"}}}
_SHAPE = {"type": "object", "properties": {"pose": _POSE, "size": dict(_VEC3, description="[m] size along x, y, z "
                                                                       "(diameters; cylinder height on z)"),
                                           "color": _COLOR, "bottom_scale": {"type": "number"},
                                           "top_scale": {"type": "number"}}}
_LINE = {"type": "object", "properties": {"type": {"type": "integer", "description": "[-] 0 strip, 1 loop, 2 list"},
                                          "pose": _POSE, "thickness": {"type": "number", "description": "[m]"},
                                          "scale_invariant": {"type": "boolean"},
                                          "points": {"type": "array", "items": dict(_VEC3, description="[m]")},
                                          "color": _COLOR, "colors": {"type": "array", "items": _COLOR},
                                          "indices": {"type": "array", "items": {"type": "integer"}}}}
_ANY = {"type": "array", "items": {"type": "object"}}
SCHEMA = {
    "$schema": "https://json-schema.org/draft/2020-12/schema", "title": SCHEMA_NAME,
    "description": "An update to the entities of a 3D scene (the fields this exporter writes)",
    "type": "object",
    "properties": {
        "deletions": _ANY,
        "entities": {"type": "array", "items": {"type": "object", "properties": {
            "timestamp": _TIME, "frame_id": {"type": "string"}, "id": {"type": "string"},
            "lifetime": dict(_TIME, description="[s, ns] 0 = until replaced"), "frame_locked": {"type": "boolean"},
            "metadata": {"type": "array", "items": {"type": "object", "properties": {
                "key": {"type": "string"}, "value": {"type": "string"}}}},
            "arrows": _ANY, "cubes": {"type": "array", "items": _SHAPE},
            "spheres": {"type": "array", "items": _SHAPE}, "cylinders": {"type": "array", "items": _SHAPE},
            "lines": {"type": "array", "items": _LINE}, "triangles": _ANY, "texts": _ANY, "models": _ANY}}}},
}


def _color(c, a):
    r, g, b = scene.hex_rgb(c)
    return {"r": r / 255.0, "g": g / 255.0, "b": b / 255.0, "a": a}


def _v(p):
    return {"x": float(p[0]), "y": float(p[1]), "z": float(p[2])}


def _q(q):
    return {"x": float(q[0]), "y": float(q[1]), "z": float(q[2]), "w": float(q[3])}


def _pose(p, q=(0.0, 0.0, 0.0, 1.0)):
    return {"position": _v(p), "orientation": _q(q)}


def quat_z_to(u):
    """Unit quaternion (x, y, z, w) turning z onto the unit vector u."""
    z = np.array([0.0, 0.0, 1.0])
    d = float(np.dot(z, u))
    if d < -1.0 + 1e-12:
        return [1.0, 0.0, 0.0, 0.0]
    c = np.cross(z, u)
    q = np.array([c[0], c[1], c[2], 1.0 + d])
    return (q / np.linalg.norm(q)).tolist()


def capsule(a, b, r, color):
    """(cylinders, spheres) of the capsule a-b of radius r."""
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    d = b - a
    L = float(np.linalg.norm(d))
    sph = [{"pose": _pose(p), "size": _v([2 * r] * 3), "color": color} for p in ((a,) if L < 1e-9 else (a, b))]
    cyl = [] if L < 1e-9 else [{"pose": _pose((a + b) / 2, quat_z_to(d / L)), "size": _v([2 * r, 2 * r, L]),
                                "bottom_scale": 1.0, "top_scale": 1.0, "color": color}]
    return cyl, sph


def entity(eid, stamp, cylinders=(), spheres=(), cubes=(), lines=(), metadata=None):
    return {"timestamp": stamp, "frame_id": "world", "id": eid, "lifetime": {"sec": 0, "nsec": 0},
            "frame_locked": False, "metadata": [{"key": k, "value": str(v)} for k, v in (metadata or {}).items()],
            "arrows": [], "cubes": list(cubes), "spheres": list(spheres), "cylinders": list(cylinders),
            "lines": list(lines), "triangles": [], "texts": [], "models": []}


def _shape_prims(kind, size, T, color):
    p, R = T[:3, 3], T[:3, :3]
    q = scene.quat_of(R)
    if kind == "sphere":
        return [], [{"pose": _pose(p), "size": _v([2 * size[0]] * 3), "color": color}], []
    if kind == "cylinder":  # URDF and Foxglove cylinders share the z axis
        return [{"pose": _pose(p, q), "size": _v([2 * size[0], 2 * size[0], size[1]]), "bottom_scale": 1.0,
                 "top_scale": 1.0, "color": color}], [], []
    return [], [], [{"pose": _pose(p, q), "size": _v(size), "color": color}]


def updates(frames, layout, stamps):
    """[SceneUpdate dict] for the frames (stamps[i]: {"sec", "nsec"} of frame i)."""
    out = []
    for i, f in enumerate(frames):
        st = stamps[i]
        ents = []
        if i == 0:
            t = layout.cell["table"]
            ents.append(entity("table", st, cubes=[{"pose": _pose(t["center"]), "size": _v(t["size"]),
                                                   "color": _color(scene.TABLE_COLOR, 1.0)}]))
            pts = [_v(p) for p in layout.tcp_path] if layout.tcp_path is not None else []
            ents.append(entity("tcp_path", st, lines=[{"type": 0, "pose": _pose([0, 0, 0]), "thickness": 0.004,
                                                       "scale_invariant": False, "points": pts,
                                                       "color": _color(scene.TCP_PATH_COLOR, 1.0), "colors": [],
                                                       "indices": []}]))
        cyl, sph, cub = [], [], []
        for k, shapes in sorted(layout.shapes.items()):
            for kind, size, T_L_G in shapes:
                c, s, b = _shape_prims(kind, size, f["links_W"][k] @ T_L_G, _color(scene.LINK_COLOR, 1.0))
                cyl += c
                sph += s
                cub += b
        ents.append(entity("robot_links", st, cyl, sph, cub))
        cyl, sph = [], []
        for p in f["robot"]:
            c, s = capsule(p["a"], p["b"], p["r"], _color(scene.GROUP_COLORS.get(p["group"], 0x808080),
                                                        scene.PROXY_OPACITY))
            cyl += c
            sph += s
        ents.append(entity("robot_proxies", st, cyl, sph))
        cyl, sph = [], []
        col = _color(scene.MODE_COLORS.get(f["mode"], 0x808080), scene.HUMAN_OPACITY)
        for h in f["human"] or []:
            if h["active"] and h["a"] is not None:
                c, s = capsule(h["a"], h["b"], h["r"], col)
                cyl += c
                sph += s
        ents.append(entity("human", st, cyl, sph, metadata={"mode": f["mode"], "t_s": f"{f['t']:.3f}"}))
        cyl, sph = [], []
        for a, b, r in f["truth"] or []:
            c, s = capsule(a, b, r, _color(scene.TRUTH_COLOR, 1.0))
            cyl += c
            sph += s
        ents.append(entity("person_truth", st, cyl, sph))
        lines, sph = [], []
        if f["witness"] is not None:
            pr, ph = f["witness"]
            lines.append({"type": 2, "pose": _pose([0, 0, 0]), "thickness": 0.006, "scale_invariant": False,
                          "points": [_v(pr), _v(ph)], "color": _color(scene.WITNESS_COLOR, 1.0), "colors": [],
                          "indices": []})
            if f["r_stop_eff"] is not None:
                sph.append({"pose": _pose(pr), "size": _v([2 * f["r_stop_eff"]] * 3),
                            "color": _color(scene.STOP_COLOR, 0.12)})
        ents.append(entity("witness", st, spheres=sph, lines=lines))
        out.append({"deletions": [], "entities": ents})
    return out

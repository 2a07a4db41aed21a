"""The Meshcat scene of a run: what is drawn where, and its state per frame.

Scene tree (under /meshcat; frames: W world, z up; Meshcat's own root turns z up):
  cell/table                    the table box of data/cell.json
  robot/L<k>                    link frames (0 base, 1..7, 8 flange), posed per frame from fwcli;
    visual/<j>                  data/panda.urdf visual geometry (static, link frame)
    proxy/<i>/{cyl,a,b}         the firmware's proxies (SAFETY_DEFAULT_PROXIES, link frame),
                                semi-transparent, coloured by group
  human/<name>/{cyl,a,b}/<MODE> the firmware's human capsules (semi-transparent); the part is posed
                                per frame, and of its <MODE> children only the one of the
                                supervisor's current mode is visible: the colour is the mode's
  truth/<part>/{cyl,a,b}        the simulated person (SIM_TRUTH: true capsules), opaque grey
  witness                       the segment between the witness points of d_raw
  stop_radius                   wire sphere of radius r_stop_eff around the robot witness point
  tcp_path                      the TCP path of the whole run (static line)
A capsule is a unit-height cylinder (Meshcat's axis y) scaled to |b - a| between two spheres.

state(frame) gives {path: (position, quaternion xyzw, scale)} and {path: visible}; the static
export turns these into Meshcat animation tracks (viz/export.py), live mode into set_transform
and set_property calls (viz/live.py).
"""

import uuid

import numpy as np

from . import urdf

MODE_COLORS = {"INIT": 0x9e9e9e, "TRACK": 0x2ca02c, "CAUTION": 0xff9f0a, "HOLD": 0xd62728,
               "RECOVERY": 0x1f77b4, "FAULT": 0xb000b5}
GROUP_COLORS = {"proximal": 0x6a8caf, "mid": 0x7f9fbf, "distal": 0x5f7f9f}
LINK_COLOR = 0xe6e6e6
TRUTH_COLOR = 0x8f8f8f
TABLE_COLOR = 0xb9a98f
WITNESS_COLOR = 0x202020
STOP_COLOR = 0x404040
TCP_PATH_COLOR = 0x6a3d9a
HUMAN_OPACITY = 0.55
PROXY_OPACITY = 0.22
BACKGROUND_RGB = (0.98, 0.98, 0.98)  # uniform background (Meshcat's gradient, both ends equal; 0..1)
# View: the point of W the camera orbits (Meshcat's orbit centre is its scene origin, so the scene
# root /meshcat is shifted by -VIEW_CENTER_W) and the camera's offset from it in W [m].
VIEW_CENTER_W = (0.2, -0.3, 1.0)
CAMERA_OFFSET_W = (1.5, -0.75, 0.55)
FLOOR_COLOR = 0xdedede

_UUID_NS = uuid.UUID("6f1b7c5e-3f0e-4c1a-9d4e-7a2b8c9d0e1f")


def hex_rgb(c):
    return ((c >> 16) & 255, (c >> 8) & 255, c & 255)


def quat_y_to(u):
    """Unit quaternion (x, y, z, w) turning the y axis onto the unit vector u."""
    y = np.array([0.0, 1.0, 0.0])
    d = float(np.dot(y, u))
    if d < -1.0 + 1e-12:
        return [1.0, 0.0, 0.0, 0.0]  # 180 deg about x
    c = np.cross(y, u)
    q = np.array([c[0], c[1], c[2], 1.0 + d])
    return (q / np.linalg.norm(q)).tolist()


def quat_of(R):
    """Unit quaternion (x, y, z, w) of a rotation matrix (Shepperd's method)."""
    t = np.trace(R)
    if t > 0:
        s = 2.0 * np.sqrt(t + 1.0)
        q = [(R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s, 0.25 * s]
    else:
        i = int(np.argmax(np.diag(R)))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = 2.0 * np.sqrt(1.0 + R[i, i] - R[j, j] - R[k, k])
        q = [0.0, 0.0, 0.0, (R[k, j] - R[j, k]) / s]
        q[i] = 0.25 * s
        q[j] = (R[j, i] + R[i, j]) / s
        q[k] = (R[k, i] + R[i, k]) / s
    q = np.asarray(q)
    return (q / np.linalg.norm(q)).tolist()


def capsule_parts(a, b):
    """{'cyl': pose, 'a': pose, 'b': pose} of a capsule a-b [m]; pose = (pos, quat xyzw, scale)."""
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    d = b - a
    L = float(np.linalg.norm(d))
    q = quat_y_to(d / L) if L > 1e-9 else [0.0, 0.0, 0.0, 1.0]
    one = [1.0, 1.0, 1.0]
    return {"cyl": (((a + b) / 2).tolist(), q, [1.0, max(L, 1e-6), 1.0]),
            "a": (a.tolist(), [0.0, 0.0, 0.0, 1.0], one), "b": (b.tolist(), [0.0, 0.0, 0.0, 1.0], one)}


def matrix(pose):
    """4x4 of (pos, quat xyzw, scale)."""
    p, q, s = pose
    x, y, z, w = q
    R = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                  [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                  [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    T = np.eye(4)
    T[:3, :3] = R * np.asarray(s)[None, :]
    T[:3, 3] = p
    return T


class Layout:
    """The scene of one run: static objects (objects()) and the per-frame state (state(frame))."""

    def __init__(self, tables, cell, modes=tuple(MODE_COLORS), tcp_path=None, truth_radii=None,
                 shapes=None):
        self.tables = tables
        self.cell = cell
        self.modes = tuple(m for m in MODE_COLORS if m in modes)
        self.tcp_path = tcp_path
        self.truth_radii = truth_radii
        self.shapes = shapes if shapes is not None else urdf.link_shapes()
        h = tables["human_cfg"]
        # human volumes as fwcli names them; spheres (a == b by construction) have no cylinder
        self.human = {"r_upper_arm": h["r_upper_arm"], "r_forearm": h["r_forearm"],
                      "l_upper_arm": h["r_upper_arm"], "l_forearm": h["r_forearm"], "torso": h["r_torso"],
                      "head": h["r_head"], "r_hand": h["r_hand"], "l_hand": h["r_hand"], "keepout": h["r_keepout"]}
        self.spheres = {"head", "r_hand", "l_hand"}

    # ---- static objects: [(path, kind, size, color, opacity, wireframe, T or None)] ----
    def objects(self):
        out = []
        t = self.cell["table"]
        T = np.eye(4)
        T[:3, 3] = t["center"]
        out.append(("cell/table", "box", tuple(t["size"]), TABLE_COLOR, 1.0, False, T))
        T = np.eye(4)
        T[2, 3] = -0.005
        out.append(("cell/floor", "box", (4.0, 4.0, 0.01), FLOOR_COLOR, 1.0, False, T))
        for k, shapes in sorted(self.shapes.items()):
            for j, (kind, size, T_L_G) in enumerate(shapes):
                T = T_L_G
                if kind == "cylinder":  # URDF cylinders run along z, Meshcat's along y
                    Rx = np.eye(4)
                    Rx[1:3, 1:3] = [[0.0, -1.0], [1.0, 0.0]]
                    T = T_L_G @ Rx
                out.append((f"robot/L{k}/visual/{j}", kind, size, LINK_COLOR, 1.0, False, T))
        for i, p in enumerate(self.tables["proxies_L"]):
            col = GROUP_COLORS.get(p["group"], 0x808080)
            for part, pose in capsule_parts(p["a"], p["b"]).items():
                kind = "cylinder" if part == "cyl" else "sphere"
                size = (p["r"], 1.0) if part == "cyl" else (p["r"],)
                out.append((f"robot/L{p['link']}/proxy/{i}/{part}", kind, size, col, PROXY_OPACITY, False,
                            matrix(pose)))
        for name, r in self.human.items():
            for part in self._parts(name):
                for m in self.modes:
                    kind = "cylinder" if part == "cyl" else "sphere"
                    size = (r, 1.0) if part == "cyl" else (r,)
                    out.append((f"human/{name}/{part}/{m}", kind, size, MODE_COLORS[m], HUMAN_OPACITY, False, None))
        if self.truth_radii is not None:
            for p, r in enumerate(self.truth_radii):
                for part in ("cyl", "a", "b"):
                    kind = "cylinder" if part == "cyl" else "sphere"
                    size = (r, 1.0) if part == "cyl" else (r,)
                    out.append((f"truth/{p}/{part}", kind, size, TRUTH_COLOR, 1.0, False, None))
        out.append(("witness", "cylinder", (0.004, 1.0), WITNESS_COLOR, 1.0, False, None))
        out.append(("stop_radius", "sphere", (1.0,), STOP_COLOR, 0.2, True, None))
        return out

    def _parts(self, name):
        return ("a",) if name in self.spheres else ("cyl", "a", "b")

    # ---- per-frame state ----
    def state(self, f):
        """(poses {path: (pos, quat, scale)}, visible {path: bool}) of a frame (viz/frames.py)."""
        poses, vis = {}, {}
        for k, T in enumerate(f["links_W"]):
            poses[f"robot/L{k}"] = (T[:3, 3].tolist(), quat_of(T[:3, :3]), [1.0, 1.0, 1.0])
        human = {c["name"]: c for c in (f["human"] or [])}
        for name in self.human:
            c = human.get(name)
            on = c is not None and c["active"] and c["a"] is not None and c["b"] is not None
            vis[f"human/{name}"] = bool(on)
            if on:
                for part, pose in capsule_parts(c["a"], c["b"]).items():
                    if part in self._parts(name):
                        poses[f"human/{name}/{part}"] = pose
            for part in self._parts(name):
                for m in self.modes:
                    vis[f"human/{name}/{part}/{m}"] = m == f["mode"]
        if self.truth_radii is not None:
            for p in range(len(self.truth_radii)):
                on = f["truth"] is not None
                vis[f"truth/{p}"] = on
                if on:
                    a, b, _ = f["truth"][p]
                    for part, pose in capsule_parts(a, b).items():
                        poses[f"truth/{p}/{part}"] = pose
        w = f["witness"]
        vis["witness"] = w is not None
        vis["stop_radius"] = w is not None and f["r_stop_eff"] is not None
        if w is not None:
            poses["witness"] = capsule_parts(w[0], w[1])["cyl"]
            if f["r_stop_eff"] is not None:
                r = f["r_stop_eff"]
                poses["stop_radius"] = (np.asarray(w[0]).tolist(), [0.0, 0.0, 0.0, 1.0], [r, r, r])
        return poses, vis


def meshcat_object(path, kind, size, color, opacity, wireframe):
    """A meshcat Mesh with uuids derived from the path (the export is byte-reproducible and carries
    no host identity: meshcat's default uuid1 embeds the machine's MAC address)."""
    import meshcat.geometry as g
    if kind == "box":
        geom = g.Box(list(size))
    elif kind == "sphere":
        geom = g.Sphere(size[0])
    elif kind == "cylinder":
        geom = g.Cylinder(size[1], radius=size[0])
    else:
        raise ValueError(f"unknown shape {kind}")
    mat = g.MeshLambertMaterial(color=color, opacity=opacity, transparent=opacity < 1.0, wireframe=wireframe)
    obj = g.Mesh(geom, mat)
    geom.uuid = str(uuid.uuid5(_UUID_NS, path + "#geometry"))
    mat.uuid = str(uuid.uuid5(_UUID_NS, path + "#material"))
    obj.uuid = str(uuid.uuid5(_UUID_NS, path + "#object"))
    return obj


def tcp_line(points):
    import meshcat.geometry as g
    pts = np.asarray(points, dtype=np.float32).T
    geom = g.PointsGeometry(pts)
    mat = g.LineBasicMaterial(color=TCP_PATH_COLOR, linewidth=2.0)
    obj = g.Line(geom, mat)
    geom.uuid = str(uuid.uuid5(_UUID_NS, "tcp_path#geometry"))
    mat.uuid = str(uuid.uuid5(_UUID_NS, "tcp_path#material"))
    obj.uuid = str(uuid.uuid5(_UUID_NS, "tcp_path#object"))
    return obj


def draw_static(vis, layout):
    """Send the static scene: background, camera, default axes off, every object of the layout."""
    vis["/Background"].set_property("top_color", list(BACKGROUND_RGB))
    vis["/Background"].set_property("bottom_color", list(BACKGROUND_RGB))
    vis["/Axes"].set_property("visible", False)
    vis["/Grid"].set_property("visible", False)  # Meshcat's grid lies at its origin: the floor is ours
    T = np.eye(4)
    T[:3, 3] = -np.asarray(VIEW_CENTER_W)
    vis.set_transform(T)
    x, y, z = CAMERA_OFFSET_W  # the camera's parent frame is z-up W turned +90 deg about x: (x, z, -y)
    vis["/Cameras/default/rotated/<object>"].set_property("position", [x, z, -y])
    _draw(vis, layout.objects())
    if layout.tcp_path is not None and len(layout.tcp_path) > 1:
        vis["tcp_path"].set_object(tcp_line(layout.tcp_path))


def _draw(vis, objects):
    for path, kind, size, color, opacity, wire, T in objects:
        vis[path].set_object(meshcat_object(path, kind, size, color, opacity, wire))
        if T is not None:
            vis[path].set_transform(T)


def draw_truth(vis, layout):
    """Send the simulated person's parts (live mode: once the first SIM_TRUTH told their radii)."""
    _draw(vis, [o for o in layout.objects() if o[0].startswith("truth/")])

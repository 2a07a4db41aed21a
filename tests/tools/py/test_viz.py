"""viz (tools/viz) and fwcli capsules: the firmware's geometry as JSON agrees with its own
definitions and with data/panda.urdf; scene.html of a real run is one self-contained,
reproducible Meshcat export; in Debian's headless Chromium (served on loopback, kept off the
network) it renders, its animation stepped to the first HOLD shows the human capsules in the HOLD
colour (and not before the stop), with no console error; live mode draws what the bus says."""

import base64
import math
import os
import random
import re
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

from report import record

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
_BUILD = os.path.join(ROOT, os.environ.get("FW_BUILD", "build"))
sys.path.insert(0, os.path.abspath(os.environ.get("LCMTYPES_PY", os.path.join(_BUILD, "lcmtypes", "python"))))
FWCLI = os.environ.get("FWCLI", os.path.join(_BUILD, "bin", "fwcli"))
os.environ.setdefault("FWCLI", FWCLI)
Q0 = [0.0, -0.785398163, 0.0, -2.35619449, 0.0, 1.57079633, 0.785398163]
HOLD = 3


def fwcli(lines):
    r = subprocess.run([FWCLI, "capsules"], input="".join(l + "\n" for l in lines), capture_output=True, text=True,
                       timeout=60)
    assert r.returncode == 0, r.stderr
    import json
    return [json.loads(l) for l in r.stdout.splitlines()]


def skeleton(dx=0.0):
    """A standing person on the -y side (HC SC HEAD LS LE LW RS RE RW ABD SPINE), world frame."""
    return [[0 + dx, -0.6, 1.0], [dx, -0.6, 1.4], [dx, -0.6, 1.62], [0.2 + dx, -0.6, 1.4], [0.3 + dx, -0.5, 1.15],
            [0.35 + dx, -0.4, 0.95], [-0.2 + dx, -0.6, 1.4], [-0.3 + dx, -0.5, 1.15], [-0.35 + dx, -0.4, 0.95],
            [dx, -0.6, 1.1], [dx, -0.6, 1.25]]


# ---------------------------------------------------------------- fwcli capsules (C geometry)

def test_fwcli_capsules_poses_the_proxy_table_on_the_link_frames_and_builds_the_documented_human_capsules():
    import json
    T_W_B = [[1, 0, 0, 0.1], [0, 1, 0, -0.2], [0, 0, 1, 0.75], [0, 0, 0, 1]]
    req = {"q": [0.3, -0.5, 0.2, -2.0, 0.1, 1.8, 0.4], "T_W_B": T_W_B, "skeleton": skeleton(),
           "human": {"r_torso": 0.2, "hand_spheres": True}}
    out = fwcli([json.dumps(req)])[0]
    assert len(out["proxies_L"]) == 14 and len(out["robot"]) == 14 and len(out["links_W"]) == 9
    np.testing.assert_allclose(out["links_W"][0], T_W_B, atol=1e-12)
    for p, w in zip(out["proxies_L"], out["robot"]):
        T = np.asarray(out["links_W"][p["link"]])  # link 0 = base: posed with T_W_B itself
        for end in "ab":
            np.testing.assert_allclose(w[end], T[:3, :3] @ p[end] + T[:3, 3], atol=1e-9)
        assert w["r"] == p["r"] and w["group"] == p["group"] and p["group"] in ("proximal", "mid", "distal")
    hum = {c["name"]: c for c in out["human"]}
    s = np.asarray(skeleton())
    assert hum["torso"]["a"] == list(s[9]) and hum["torso"]["b"] == list(s[10]) and hum["torso"]["r"] == 0.2
    assert hum["r_upper_arm"]["a"] == list(s[6]) and hum["r_upper_arm"]["b"] == list(s[7])
    assert hum["head"]["a"] == hum["head"]["b"] == list(s[2])
    # hand sphere: hand_offset beyond the wrist along elbow -> wrist
    u = (s[8] - s[7]) / np.linalg.norm(s[8] - s[7])
    np.testing.assert_allclose(hum["r_hand"]["a"], s[8] + out["human_cfg"]["hand_offset"] * u, atol=1e-12)
    assert hum["keepout"]["active"] is False and hum["r_hand"]["active"] is True
    assert out["human_cfg"]["r_torso"] == 0.2 and 0 < out["human_cfg"]["r_forearm"] < out["human_cfg"]["r_upper_arm"]


def test_fwcli_capsules_aligns_the_skeleton_with_T_W_S_and_refuses_bad_input_line_by_line():
    import json
    T = [[0, -1, 0, 0.5], [1, 0, 0, 0], [0, 0, 1, 0.1], [0, 0, 0, 1]]  # Rz(90 deg), offset
    out = fwcli([json.dumps({"skeleton": skeleton(), "T_W_S": T}), json.dumps({"skeleton": skeleton()[:10]}),
                 json.dumps({"q": [0] * 6}), json.dumps({"human": {"r_torso": -1}}),
                 json.dumps({"bogus": 1}), "{}"])
    head = np.asarray(T)[:3, :3] @ np.asarray(skeleton()[2]) + np.asarray(T)[:3, 3]
    np.testing.assert_allclose(out[0]["human"][5]["a"], head, atol=1e-12)
    assert "skeleton" in out[1]["error"] and "q" in out[2]["error"] and "human" in out[3]["error"]
    assert "bogus" in out[4]["error"] and "proxies_L" in out[5] and "robot" not in out[5]


def test_the_urdf_link_frames_are_the_firmware_link_frames_so_the_drawn_links_sit_on_the_proxies():
    """data/panda.urdf's joint chain (composed here from its origins and z axes) gives fwcli's
    links_W: the visual shapes drawn in link frames are where the firmware's frames are."""
    import json
    import xml.etree.ElementTree as ET
    from viz import urdf
    joints = {j.find("child").get("link"): j for j in ET.parse(urdf.URDF).getroot().findall("joint")}
    rnd = random.Random(18)
    for _ in range(5):
        q = [rnd.uniform(-1.5, 1.5) for _ in range(7)]
        q[3] = rnd.uniform(-2.8, -0.3)
        want = fwcli([json.dumps({"q": q})])[0]["links_W"]
        T = np.eye(4)
        for k, name in enumerate(urdf.LINKS[1:], start=1):
            j = joints[name]
            o = j.find("origin")
            J = np.eye(4)
            J[:3, :3] = urdf.rpy_matrix(*map(float, o.get("rpy").split()))
            J[:3, 3] = list(map(float, o.get("xyz").split()))
            if j.get("type") == "revolute":
                c, s = math.cos(q[k - 1]), math.sin(q[k - 1])
                J = J @ np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])
            T = T @ J
            np.testing.assert_allclose(T, want[k], atol=1e-9, err_msg=f"{name} at q={q}")


# ---------------------------------------------------------------- scene.html of a real run

@pytest.fixture(scope="module")
def run(tmp_path_factory):
    """A 3.2 s S4 run (with continuous SSM the first stop is at about 2.5 s) and its scene.html (no
    screenshot)."""
    d = str(tmp_path_factory.mktemp("viz"))
    sim_rc, fw_rc, err = record.record(d, 7300 + os.getpid() % 150 * 3, root=ROOT, duration=3.2, bus=True)
    assert sim_rc == 0 and fw_rc == 0, err
    out = os.path.join(d, "report", "scene.html")
    r = viz(d, "--no-shot")
    assert r.returncode == 0, r.stderr
    return d, out


def viz(*args, timeout=300):
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path), FWCLI=FWCLI)
    return subprocess.run([sys.executable, "-m", "viz", *args], capture_output=True, text=True, env=env, cwd=ROOT,
                          timeout=timeout)


def first_hold(run_dir):
    """(t of the first entry into HOLD, t in the middle of the mode interval just before it), from
    the telemetry of the flight record."""
    import lcm
    from hrc import lcmt_fw_telemetry
    tel = [lcmt_fw_telemetry.decode(ev.data) for ev in lcm.EventLog(os.path.join(run_dir, "fw.lcmlog"), "r")
           if ev.channel == "FW_TELEMETRY"]
    k = next(i for i in range(1, len(tel)) if tel[i].mode == HOLD and tel[i - 1].mode != HOLD)
    j = k - 1
    while j > 0 and tel[j - 1].mode == tel[k - 1].mode:
        j -= 1
    return tel[k].t, (tel[j].t + tel[k - 1].t) / 2, tel[k - 1].mode


def test_scene_html_is_one_self_contained_meshcat_file_with_the_animation(run):
    d, out = run
    page = open(out, encoding="utf-8").read()
    assert page.lstrip().startswith("<!DOCTYPE html>") and "MeshCat.Viewer" in page
    # nothing is fetched from anywhere: no src/href to a URL, every command an inline data: blob
    assert not re.search(r"""(src|href)\s*=\s*["']?(https?:)?//""", page)
    blobs = re.findall(r'fetch\("data:application/octet-binary;base64,([A-Za-z0-9+/=]+)"\)', page)
    import umsgpack
    cmds = [umsgpack.unpackb(base64.b64decode(b)) for b in blobs]
    anim = [c for c in cmds if c["type"] == "set_animation"]
    assert len(anim) == 1
    paths = {a["path"] for a in anim[0]["animations"]}
    assert "/meshcat/robot/L7" in paths and "/meshcat/human/torso/cyl" in paths and "/meshcat/witness" in paths
    objects = {c["path"] for c in cmds if c["type"] == "set_object"}
    assert {"/meshcat/human/torso/cyl/HOLD", "/meshcat/robot/L4/proxy/8/cyl", "/meshcat/cell/table",
            "/meshcat/tcp_path", "/meshcat/stop_radius"} <= objects
    # the link track follows the telemetry's q through the firmware's FK: the last key is the last tick
    import json
    import lcm
    from hrc import lcmt_fw_telemetry
    last = [lcmt_fw_telemetry.decode(ev.data) for ev in lcm.EventLog(os.path.join(d, "fw.lcmlog"), "r")
            if ev.channel == "FW_TELEMETRY"][-1]
    T = np.asarray(fwcli([json.dumps({"q": list(last.q), "T_W_B": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0.75],
                                                                  [0, 0, 0, 1]]})])[0]["links_W"][7])
    clip = next(a["clip"] for a in anim[0]["animations"] if a["path"] == "/meshcat/robot/L7")
    pos = next(t for t in clip["tracks"] if t["name"] == ".position")["keys"][-1]
    assert abs(pos["time"] / clip["fps"] - last.t) < 1e-9
    np.testing.assert_allclose(pos["value"], T[:3, 3], atol=1e-9)


def test_scene_html_is_reproducible_and_names_no_host(run, tmp_path):
    d, out = run
    again = str(tmp_path / "again.html")
    r = viz(os.path.join(d, "fw.lcmlog"), "--truth", os.path.join(d, "run.lcmlog"), "--out", again, "--no-shot")
    assert r.returncode == 0, r.stderr
    a, b = open(out, "rb").read(), open(again, "rb").read()
    # the title names the input; everything else (uuids included) is the same bytes
    assert re.sub(rb"<b>Run [^<]*</b>|\"title\": \"[^\"]*\"", b"", a) == re.sub(rb"<b>Run [^<]*</b>|\"title\": \"[^\"]*\"", b"", b)


def test_a_bad_input_is_one_error_line():
    r = viz("/nonexistent-run-dir", "--no-shot")
    assert r.returncode == 2 and r.stderr.strip().splitlines()[-1].startswith("viz: error: ")


# ---------------------------------------------------------------- the real browser

def _hue_mask(rgb, color, tol_deg=12.0):
    """Pixels of the colour's hue (+- tol_deg), saturated (> 0.35) and not dark."""
    import colorsys
    h0 = colorsys.rgb_to_hsv(*[c / 255.0 for c in color])[0] * 360.0
    x = rgb.astype(np.float64) / 255.0
    mx, mn = x.max(axis=2), x.min(axis=2)
    sat = np.where(mx > 0, (mx - mn) / np.maximum(mx, 1e-9), 0)
    r, g, b = x[..., 0], x[..., 1], x[..., 2]
    d = np.maximum(mx - mn, 1e-9)
    h = np.where(mx == r, (g - b) / d % 6, np.where(mx == g, (b - r) / d + 2, (r - g) / d + 4)) * 60.0
    dh = np.abs((h - h0 + 180.0) % 360.0 - 180.0)
    return (dh < tol_deg) & (sat > 0.35) & (mx > 0.25)


@pytest.mark.skipif(not os.access("/usr/bin/chromium", os.X_OK), reason="no /usr/bin/chromium (scripts/deps.sh)")
def test_headless_chromium_renders_the_scene_and_the_first_hold_shows_the_hold_colour(run):
    import io
    from PIL import Image
    from viz import scene, shot
    d, out = run
    t_hold, t_before, mode_before = first_hold(d)
    res = shot.render(out, [t_hold + 0.0005, t_before])
    errors = [t for typ, t in res["console"] if typ == "error"] + res["page_errors"]
    assert not errors, errors
    assert not res["blocked"], res["blocked"]  # the page asked for nothing outside its own server
    assert "SwiftShader" in res["info"]["renderer"] or res["info"]["renderer"]
    assert abs(res["info"]["duration"] - 3.2) < 0.05  # the clip spans the run (controller time)
    imgs = [np.asarray(Image.open(io.BytesIO(p)).convert("RGB")) for p in res["png"]]
    bg = np.array([round(255 * c) for c in scene.BACKGROUND_RGB])
    for im in imgs:
        assert im.shape[:2] == (shot.VIEWPORT["height"], shot.VIEWPORT["width"])
        drawn = np.abs(im.astype(int) - bg).sum(axis=2) > 12
        assert drawn.mean() > 0.10, f"only {drawn.mean():.3f} of the pixels are not background"
    hold_rgb = scene.hex_rgb(scene.MODE_COLORS["HOLD"])
    before_rgb = scene.hex_rgb(scene.MODE_COLORS[("INIT", "TRACK", "CAUTION", "HOLD", "RECOVERY", "FAULT")[mode_before]])
    n_hold_at_stop, n_hold_before = _hue_mask(imgs[0], hold_rgb).sum(), _hue_mask(imgs[1], hold_rgb).sum()
    n_prev_at_stop, n_prev_before = _hue_mask(imgs[0], before_rgb).sum(), _hue_mask(imgs[1], before_rgb).sum()
    print(f"first HOLD at t = {t_hold:.3f} s: HOLD-coloured pixels {n_hold_at_stop} (before: {n_hold_before}), "
          f"previous mode's colour {n_prev_at_stop} (before: {n_prev_before}); renderer {res['info']['renderer']}")
    # the overlay's legend shows every mode colour (about 100 pixels each) in both pictures
    assert n_hold_at_stop > 2000 and n_hold_before < 300
    assert n_prev_before > 2000 and n_prev_at_stop < 300


# ---------------------------------------------------------------- live mode

def test_live_mode_draws_the_robot_and_the_mode_the_bus_reports(tmp_path):
    import json
    import lcm
    import umsgpack
    from hrc import lcmt_fw_telemetry, lcmt_human_skeleton
    port = 7500 + os.getpid() % 100 * 2
    url = f"udpm://239.255.76.67:{port}?ttl=0"
    snap = str(tmp_path / "live.html")
    q = [0.2, -0.6, 0.1, -2.1, 0.05, 1.6, 0.7]
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path), FWCLI=FWCLI)
    p = subprocess.Popen([sys.executable, "-m", "viz", "--live", "--lcm-url", url, "--duration", "3", "--snapshot",
                          snap], env=env, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    lc = lcm.LCM(url)
    stop = threading.Event()

    def publish():
        k = 0
        while not stop.is_set():
            m = lcmt_fw_telemetry()
            m.utime, m.t, m.mode, m.q = k * 20000, k * 0.02, HOLD, q
            m.r_stop_eff = 0.3
            m.p_W_witness_robot, m.p_W_witness_human = [0.3, -0.2, 1.1], [0.3, -0.4, 1.1]
            m.p_W_tcp = [0.3, -0.1, 1.2]
            lc.publish("FW_TELEMETRY", m.encode())
            s = lcmt_human_skeleton()
            s.utime, s.seq, s.valid, s.p_W, s.joint_valid = k * 20000, k, 1, skeleton(), [1] * 11
            lc.publish("HUMAN_SKELETON", s.encode())
            k += 1
            time.sleep(0.02)

    th = threading.Thread(target=publish, daemon=True)
    th.start()
    try:
        _, err = p.communicate(timeout=120)
    finally:
        stop.set()
        th.join(timeout=5)
    assert p.returncode == 0, err
    assert "viz: open http://127.0.0.1:" in err and re.search(r"FW_TELEMETRY [1-9]\d*", err), err
    page = open(snap, encoding="utf-8").read()
    cmds = [umsgpack.unpackb(base64.b64decode(b)) for b in
            re.findall(r'fetch\("data:application/octet-binary;base64,([A-Za-z0-9+/=]+)"\)', page)]
    tf = {c["path"]: np.asarray(c["matrix"]).reshape(4, 4).T for c in cmds if c["type"] == "set_transform"}
    want = np.asarray(fwcli([json.dumps({"q": q, "T_W_B": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0.75],
                                                          [0, 0, 0, 1]]})])[0]["links_W"][7])
    np.testing.assert_allclose(tf["/meshcat/robot/L7"], want, atol=1e-9)
    np.testing.assert_allclose(tf["/meshcat/human/torso/a"][:3, 3], skeleton()[9], atol=1e-9)
    vis = {}
    for c in cmds:
        if c["type"] == "set_property" and c["property"] == "visible":
            vis.setdefault(c["path"], []).append(c["value"])
    assert vis["/meshcat/human/torso/cyl/HOLD"][-1] is True and vis["/meshcat/human/torso/cyl/TRACK"][-1] is False

"""Kinect v2 CSV import: joint mapping, camera-to-world alignment, validity and time columns."""

import numpy as np
import pytest
from conftest import THESIS_P0, THESIS_R, Y_UP, rz

from traces import kinect2, read_trace
from traces.mapping import KINECT2_JOINTS

# camera-space positions [m] of one standing person 2 m in front of the sensor
BASE = {
    "SpineBase": (0.00, -0.30, 2.00), "SpineMid": (0.00, 0.00, 2.02), "SpineShoulder": (0.00, 0.25, 2.03),
    "Neck": (0.00, 0.32, 2.03), "Head": (0.00, 0.45, 2.02),
    "ShoulderLeft": (0.20, 0.22, 2.05), "ElbowLeft": (0.25, -0.05, 2.05), "WristLeft": (0.27, -0.30, 2.00),
    "HandLeft": (0.27, -0.36, 1.98),
    "ShoulderRight": (-0.20, 0.22, 2.05), "ElbowRight": (-0.30, 0.00, 1.90), "WristRight": (-0.35, 0.10, 1.65),
    "HandRight": (-0.36, 0.12, 1.60),
}
NEEDED = ["SpineBase", "SpineMid", "SpineShoulder", "Head", "ShoulderLeft", "ElbowLeft", "WristLeft",
          "ShoulderRight", "ElbowRight", "WristRight"]


def write_csv(path, rows, time_col="t", extra_cols=True):
    """rows: list of dicts with 't', 'tracked', 'offset' (added to every joint), 'state' overrides, 'blank'."""
    joints = NEEDED + (["Neck", "HandLeft", "HandRight"] if extra_cols else [])
    header = [time_col, "BodyIndex", "IsTracked"]
    for j in joints:
        header += [f"{j}_X", f"{j}_Y", f"{j}_Z", f"{j}_TrackingState"]
    header.append("FloorClipPlane_W")  # an unrelated column: ignored
    lines = [",".join(header)]
    for r in rows:
        cells = [str(r["t"]), str(r.get("body", 0)), str(r.get("tracked", 1))]
        for j in joints:
            p = np.array(BASE[j]) + r.get("offset", 0.0)
            xyz = [f"{v:.4f}" for v in p]
            if j == r.get("blank"):
                xyz[1] = ""
            cells += xyz + [r.get("state", {}).get(j, "Tracked")]
        cells.append("1.2")
        lines.append(",".join(cells))
    path.write_text("\n".join(lines) + "\n")
    return path


def expected(cam, R=THESIS_R, p0=THESIS_P0, up=Y_UP):
    return R @ (up @ np.asarray(cam)) + p0


def run(tmp_path, src, *opts):
    out = tmp_path / "out.csv"
    assert kinect2.main([str(src), "-o", str(out), "--quiet", *opts]) == 0
    return read_trace(out)


def test_joints_are_mapped_and_aligned_to_the_world(tmp_path):
    src = write_csv(tmp_path / "k.csv", [{"t": 10.0}, {"t": 10.033, "offset": np.array([0.1, 0.0, -0.2])}])
    tr = run(tmp_path, src)
    direct = {"HC": "SpineBase", "SC": "SpineShoulder", "HEAD": "Head", "LS": "ShoulderLeft",
              "LE": "ElbowLeft", "LW": "WristLeft", "RS": "ShoulderRight", "RE": "ElbowRight",
              "RW": "WristRight", "ABD": "SpineMid"}
    for k, off in enumerate([np.zeros(3), np.array([0.1, 0.0, -0.2])]):
        for j, s in direct.items():
            assert np.allclose(tr.joint(j)[k], expected(np.array(BASE[s]) + off), atol=1e-6), (k, j)
        chest = 0.5 * (np.array(BASE["SpineMid"]) + np.array(BASE["SpineShoulder"])) + off
        assert np.allclose(tr.joint("SPINE")[k], expected(chest), atol=1e-6)
    assert np.allclose(tr.t, [0.0, 0.033], atol=1e-9) and tr.frame_ok().all()
    # sanity of the y-up convention: the head is above the hip centre in the world
    assert tr.joint("HEAD")[0][2] - tr.joint("HC")[0][2] == pytest.approx(0.75, abs=1e-6)


def test_untracked_joints_bodies_and_blank_cells_give_invalid_frames(tmp_path):
    rows = [{"t": 0.0}, {"t": 0.1, "tracked": 0}, {"t": 0.2, "state": {"ElbowRight": "NotTracked"}},
            {"t": 0.3, "blank": "WristLeft"}, {"t": 0.4, "state": {"Head": "Inferred"}},
            {"t": 0.5, "state": {"HandLeft": "NotTracked"}}, {"t": 0.6, "blank": "Neck"}]
    src = write_csv(tmp_path / "k.csv", rows)
    tr = run(tmp_path, src)
    # hands and neck are not mapped: their state does not matter
    assert list(tr.frame_ok()) == [True, False, False, False, True, True, True]
    tr = run(tmp_path, src, "--reject-inferred")
    assert list(tr.frame_ok()) == [True, False, False, False, False, True, True]


def test_relative_time_ticks_and_body_selection(tmp_path):
    rows = [{"t": 5_000_000, "body": 2}, {"t": 5_000_000, "body": 4, "offset": 1.0},
            {"t": 5_333_333, "body": 2}, {"t": 5_333_333, "body": 4, "offset": 1.0}]
    src = write_csv(tmp_path / "k.csv", rows, time_col="RelativeTime")
    tr = run(tmp_path, src)
    assert len(tr) == 2 and np.allclose(tr.t, [0.0, 0.0333333], atol=1e-7)
    assert np.allclose(tr.joint("HC")[0], expected(BASE["SpineBase"]), atol=1e-6)
    tr = run(tmp_path, src, "--body", "4", "--absolute-time")
    assert np.allclose(tr.t, [0.5, 0.5333333], atol=1e-7)
    assert np.allclose(tr.joint("HC")[1], expected(np.array(BASE["SpineBase"]) + 1.0), atol=1e-6)


def test_a_transform_file_replaces_yaw_and_p0(tmp_path):
    src = write_csv(tmp_path / "k.csv", [{"t": 0.0}])
    R = rz(20.0) @ np.array([[1.0, 0, 0], [0, 0, -1.0], [0, 1.0, 0]])   # camera y-up folded in
    M = np.eye(4)
    M[:3, :3], M[:3, 3] = R, (0.3, -1.9, 0.1)
    (tmp_path / "T.txt").write_text("# camera to world\n" + "\n".join(" ".join(f"{v:.15g}" for v in r) for r in M))
    tr = run(tmp_path, src, "--transform", str(tmp_path / "T.txt"), "--up", "z")
    assert np.allclose(tr.joint("RW")[0], R @ np.array(BASE["WristRight"]) + M[:3, 3], atol=1e-6)


def test_a_non_rigid_transform_file_is_refused(tmp_path):
    (tmp_path / "T.txt").write_text("1 0 0 0\n0 2 0 0\n0 0 1 0\n0 0 0 1\n")
    src = write_csv(tmp_path / "k.csv", [{"t": 0.0}])
    with pytest.raises(ValueError, match="not a rotation"):
        kinect2.main([str(src), "-o", str(tmp_path / "o.csv"), "--transform", str(tmp_path / "T.txt")])
    (tmp_path / "T.txt").write_text("1 0 0 0\n0 1 0 0\n0 0 1\n0 0 0 1\n")
    with pytest.raises(ValueError, match=r"T.txt:3: expected 4 numbers, got 3"):
        kinect2.main([str(src), "-o", str(tmp_path / "o.csv"), "--transform", str(tmp_path / "T.txt")])


@pytest.mark.parametrize("edit,message", [
    (lambda L: [L[0].replace("ElbowRight_Y", "ElbowRight_Q")] + L[1:], ":1: missing column(s) ElbowRight_Y"),
    (lambda L: L[:2] + [L[2].replace("0.1,", "-0.05,", 1)], ":3: time -0.05 does not increase"),
    (lambda L: L[:2] + [L[2] + ",7"], ":3: 57 columns, header has 56"),
    (lambda L: L[:2] + [L[2].replace("Tracked", "Maybe", 1)], ":3: SpineBase_TrackingState 'Maybe'"),
])
def test_a_malformed_kinect_csv_is_refused_with_file_and_line(tmp_path, edit, message):
    src = write_csv(tmp_path / "k.csv", [{"t": 0.0}, {"t": 0.1}])
    src.write_text("\n".join(edit(src.read_text().splitlines())) + "\n")
    with pytest.raises(ValueError) as e:
        kinect2.main([str(src), "-o", str(tmp_path / "o.csv"), "--quiet"])
    assert message in str(e.value) and str(e.value).startswith(str(src)), str(e.value)


def test_a_coordinate_beyond_50_m_is_refused_with_file_and_line(tmp_path):
    # found by the fuzzer: 61050 m passed the reader and failed the trace's own check later
    src = write_csv(tmp_path / "k.csv", [{"t": 0.0}, {"t": 0.1, "offset": 61050.0}])
    with pytest.raises(ValueError) as e:
        kinect2.main([str(src), "-o", str(tmp_path / "o.csv"), "--quiet"])
    assert str(e.value).startswith(f"{src}:3: column ") and "beyond +-50 m" in str(e.value), str(e.value)


def test_the_joint_type_list_is_the_sdk_s_25_joints():
    assert len(KINECT2_JOINTS) == 25 and KINECT2_JOINTS[0] == "SpineBase" and KINECT2_JOINTS[20] == "SpineShoulder"

"""export mcap (tools/export): a real run's two logs as MCAP. The mcap reader reads the file back
(summary statistics equal a full read), every LCM channel round-trips its message count and its
values (NaN as null), there is one JSON Schema per LCM type with SI units in every field's
description, and /scene carries foxglove.SceneUpdate with the human capsules in the mode colour."""

import json
import math
import os
import re
import subprocess
import sys

import lcm
import pytest

from report import record

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
_BUILD = os.path.join(ROOT, os.environ.get("FW_BUILD", "build"))
sys.path.insert(0, os.path.abspath(os.environ.get("LCMTYPES_PY", os.path.join(_BUILD, "lcmtypes", "python"))))
FWCLI = os.environ.get("FWCLI", os.path.join(_BUILD, "bin", "fwcli"))


def export(*args):
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path), FWCLI=FWCLI)
    return subprocess.run([sys.executable, "-m", "export", *args], capture_output=True, text=True, env=env, cwd=ROOT,
                          timeout=600)


@pytest.fixture(scope="module")
def mcap_run(tmp_path_factory):
    d = str(tmp_path_factory.mktemp("export"))
    sim_rc, fw_rc, err = record.record(d, 7000 + os.getpid() % 100 * 3, root=ROOT, duration=1.2, bus=True)
    assert sim_rc == 0 and fw_rc == 0, err
    r = export("mcap", d)
    assert r.returncode == 0, r.stderr
    return d, os.path.join(d, "run.mcap"), r


def lcm_counts(path):
    out = {}
    for ev in lcm.EventLog(path, "r"):
        out[ev.channel] = out.get(ev.channel, 0) + 1
    return out


def read_mcap(path):
    from mcap.reader import make_reader
    with open(path, "rb") as f:
        r = make_reader(f)
        summary = r.get_summary()
        msgs = {}
        for schema, ch, m in r.iter_messages(log_time_order=False):
            msgs.setdefault(ch.topic, []).append((schema, ch, m))
    return summary, msgs


def plain_equal(a, b):
    """An LCM-decoded value equals its JSON form (NaN/Inf <-> null)."""
    if isinstance(a, float):
        return (b is None) if not math.isfinite(a) else (b == a)
    if isinstance(a, (list, tuple)):
        return len(a) == len(b) and all(plain_equal(x, y) for x, y in zip(a, b))
    return a == b


def test_every_lcm_message_round_trips_its_count_and_its_values(mcap_run):
    from spy.lcmtypes_table import build_table
    d, path, r = mcap_run
    summary, msgs = read_mcap(path)
    want = {f"/fw/{c}": n for c, n in lcm_counts(os.path.join(d, "fw.lcmlog")).items()}
    want.update({f"/bus/{c}": n for c, n in lcm_counts(os.path.join(d, "run.lcmlog")).items()
                 if c != "LCM_SELF_TEST"})  # lcm-logger's self test has no LCM type: counted as skipped
    got = {t: len(v) for t, v in msgs.items() if t != "/scene"}
    assert got == want
    assert {summary.channels[c].topic: n for c, n in summary.statistics.channel_message_counts.items()} == \
        dict(got, **{"/scene": len(msgs["/scene"])})
    assert "skipped 2 events of bus/LCM_SELF_TEST" in r.stderr or "LCM_SELF_TEST" not in \
        lcm_counts(os.path.join(d, "run.lcmlog"))
    assert r.stdout.strip() == f"mcap: {path} {sum(got.values()) + len(msgs['/scene'])} messages on {len(msgs)} channels"
    # values: every message of the record's telemetry, statuses and skeletons, decoded both ways
    table = build_table()
    for role, log in (("fw", "fw.lcmlog"), ("bus", "run.lcmlog")):
        evs = {}
        for ev in lcm.EventLog(os.path.join(d, log), "r"):
            evs.setdefault(ev.channel, []).append(ev)
        for ch in ("FW_TELEMETRY", "PANDA_STATUS", "HUMAN_SKELETON") + (("SIM_TRUTH",) if role == "bus" else ()):
            for ev, (_, _, m) in zip(evs[ch], msgs[f"/{role}/{ch}"]):
                cls = table[bytes(ev.data[:8])]
                lm, jm = cls.decode(ev.data), json.loads(m.data)
                assert set(jm) == set(cls.__slots__)
                bad = [k for k in cls.__slots__ if not plain_equal(getattr(lm, k), jm[k])]
                assert not bad, f"/{role}/{ch}: {bad}"
                assert m.log_time == ev.timestamp * 1000


def test_one_json_schema_per_lcm_type_with_units_in_every_description(mcap_run):
    _, path, _ = mcap_run
    summary, msgs = read_mcap(path)
    names = [s.name for s in summary.schemas.values()]
    assert len(names) == len(set(names))  # one schema per type: /fw and /bus share it
    lcm_files = sorted(f[:-4].replace("_", ".", 1) for f in os.listdir(os.path.join(ROOT, "lcmtypes"))
                       if f.endswith(".lcm"))
    for s in summary.schemas.values():
        assert s.encoding == "jsonschema"
        js = json.loads(s.data)
        assert js["title"] == s.name
        if s.name == "foxglove.SceneUpdate":
            continue
        assert s.name in lcm_files
        for field, p in js["properties"].items():
            assert re.search(r"\[[^\]]+\]", p.get("description", "")), f"{s.name}.{field}: no unit"
    for topic, lst in msgs.items():
        ch = lst[0][1]
        assert ch.message_encoding == "json"
        if topic != "/scene":
            assert summary.schemas[ch.schema_id].name == ch.metadata["lcm_type"]
    tel = json.loads(next(s for s in summary.schemas.values() if s.name == "hrc.lcmt_fw_telemetry").data)
    assert tel["properties"]["d_min"]["description"].startswith("[m] ")
    assert tel["properties"]["q"]["minItems"] == 7 and tel["properties"]["utime"]["description"].startswith("[us]")
    # a message is what its schema says: every required field, fixed arrays at their length
    for topic in ("/fw/FW_TELEMETRY", "/bus/SIM_TRUTH"):
        schema, _, m = msgs[topic][-1]
        js, jm = json.loads(schema.data), json.loads(msgs[topic][-1][2].data)
        assert set(js["required"]) == set(jm)
        for k, p in js["properties"].items():
            if p["type"] == "array" and "minItems" in p:
                assert len(jm[k]) == p["minItems"], k


def test_the_scene_channel_is_a_foxglove_scene_update_with_the_capsules_in_the_mode_colour(mcap_run):
    from viz import scene
    d, path, _ = mcap_run
    summary, msgs = read_mcap(path)
    sc = msgs["/scene"]
    assert sc[0][0].name == "foxglove.SceneUpdate"
    assert len(sc) >= 1.2 * 30  # 30 Hz over the run, plus the mode changes
    first = json.loads(sc[0][2].data)
    ids = [e["id"] for e in first["entities"]]
    assert {"table", "tcp_path", "robot_links", "robot_proxies", "human", "person_truth", "witness"} <= set(ids)
    proxies = next(e for e in first["entities"] if e["id"] == "robot_proxies")
    assert len(proxies["cylinders"]) == 14 and all(e["frame_id"] == "world" for e in first["entities"])
    seen = set()
    for _, _, m in sc:
        u = json.loads(m.data)
        h = next(e for e in u["entities"] if e["id"] == "human")
        mode = dict((kv["key"], kv["value"]) for kv in h["metadata"])["mode"]
        if h["cylinders"]:
            r, g, b = scene.hex_rgb(scene.MODE_COLORS[mode])
            c = h["cylinders"][0]["color"]
            assert (round(c["r"] * 255), round(c["g"] * 255), round(c["b"] * 255)) == (r, g, b)
            seen.add(mode)
        assert m.log_time == h["timestamp"]["sec"] * 1_000_000_000 + h["timestamp"]["nsec"]
    assert "HOLD" in seen or "CAUTION" in seen


def test_a_missing_run_is_one_error_line():
    r = export("mcap", "/nonexistent-run")
    assert r.returncode == 2 and r.stderr.strip().startswith("export: error: ")

"""tools/export mcap: a run's LCM logs as one MCAP file for Foxglove.

Channels: /fw/<CHANNEL> for every event of the firmware's flight record (fw.lcmlog) and
/bus/<CHANNEL> for every event of the bus log (run.lcmlog), message encoding json, one
jsonschema schema per LCM type (export/lcm_schema.py: field descriptions with the SI units of
lcmtypes/*.lcm; NaN and infinities are null), plus /scene (foxglove.SceneUpdate, export/foxglove.py).
log_time = publish_time = the LCM event's receive timestamp [ns] (host clock); messages are written
in log_time order. Events of no known type (lcm-logger's LCM_SELF_TEST) are counted as skipped.
Nothing secret is exported: the cell key is not in any log (the HMAC tags are, as the wire has them).
"""

import heapq
import json
import os

from spy.lcmtypes_table import build_table, to_plain, type_name

from . import foxglove, lcm_schema


def _events(path, role, table):
    import lcm
    log = lcm.EventLog(path, "r")
    try:
        for ev in log:
            yield ev.timestamp * 1000, role, ev.channel, bytes(ev.data), table.get(bytes(ev.data[:8]))
    finally:
        log.close()


def _scene_messages(fw_log, bus_log, scenario, rate_hz, fwcli):
    """[(log_time ns, SceneUpdate dict)] at rate_hz, stamped with the FW_TELEMETRY receive time of
    the same utime."""
    import lcm
    from viz import frames as frames_mod, runlog, scene
    from viz.fwgeom import FwGeom
    rec = runlog.read(fw_log, bus_log, scenario)
    fr, tables, _ = frames_mod.build(rec, FwGeom(fwcli), rate_hz)
    when = {}
    log = lcm.EventLog(fw_log, "r")
    try:
        for ev in log:
            if ev.channel == "FW_TELEMETRY":
                when.setdefault(int.from_bytes(bytes(ev.data[8:16]), "big", signed=True), ev.timestamp * 1000)
    finally:
        log.close()
    lay = scene.Layout(tables, runlog.cell_model(), tcp_path=[f["tcp"] for f in fr])
    times = [when[f["utime"]] for f in fr]
    stamps = [{"sec": t // 1_000_000_000, "nsec": t % 1_000_000_000} for t in times]
    return list(zip(times, foxglove.updates(fr, lay, stamps)))


def export(out, fw_log=None, bus_log=None, scenario=None, scene_rate_hz=30.0, fwcli=None):
    """Write `out`; returns {"messages": {topic: n}, "skipped": {"<role>/<channel>": n}}."""
    from mcap.writer import CompressionType, Writer
    table = build_table()
    schemas = lcm_schema.all_schemas()
    logs = [(p, role) for p, role in ((fw_log, "fw"), (bus_log, "bus")) if p]
    if not logs:
        raise ValueError("nothing to export: no log given")
    for p, _ in logs:
        if not os.path.exists(p):
            raise OSError(f"{p}: no such log")
    counts, skipped = {}, {}
    tmp = out + ".part"
    with open(tmp, "wb") as f:
        w = Writer(f, compression=CompressionType.ZSTD)
        w.start(profile="", library="hrc tools/export")
        schema_ids, channel_ids = {}, {}

        def channel(topic, sname, sdata, meta):
            if topic not in channel_ids:
                if sname not in schema_ids:
                    schema_ids[sname] = w.register_schema(sname, "jsonschema",
                                                          json.dumps(sdata, separators=(",", ":")).encode())
                channel_ids[topic] = w.register_channel(topic, "json", schema_ids[sname], meta)
            return channel_ids[topic]

        streams = [_events(p, role, table) for p, role in logs]
        if fw_log and scene_rate_hz > 0:
            scene_msgs = _scene_messages(fw_log, bus_log, scenario, scene_rate_hz, fwcli)
            streams.append(((t, "scene", "", m, None) for t, m in scene_msgs))
        seq = {}
        for t, role, ch, data, cls in heapq.merge(*streams, key=lambda e: e[0]):
            if role == "scene":
                cid = channel("/scene", foxglove.SCHEMA_NAME, foxglove.SCHEMA, {"source": "tools/viz frames"})
                payload, topic = data, "/scene"
            else:
                topic = f"/{role}/{ch}"
                if cls is None:
                    skipped[f"{role}/{ch}"] = skipped.get(f"{role}/{ch}", 0) + 1
                    continue
                tn = type_name(cls)
                if tn not in schemas:
                    raise ValueError(f"{tn}: no definition in lcmtypes/ (generated types and .lcm files differ)")
                cid = channel(topic, tn, schemas[tn], {"lcm_channel": ch, "lcm_type": tn,
                                                       "log": "fw.lcmlog" if role == "fw" else "run.lcmlog"})
                payload = to_plain(cls.decode(data))
            seq[topic] = seq.get(topic, 0) + 1
            w.add_message(cid, log_time=t, publish_time=t, sequence=seq[topic],
                          data=json.dumps(payload, allow_nan=False, separators=(",", ":")).encode())
            counts[topic] = counts.get(topic, 0) + 1
        w.finish()
    os.replace(tmp, out)
    return {"messages": counts, "skipped": skipped}

"""export: a run's logs in other formats.

    python -m export mcap RUN_DIR [--out FILE] [--scene-rate HZ]
    python -m export mcap --fw FW.lcmlog [--bus BUS.lcmlog] --out FILE

mcap writes RUN_DIR/run.mcap (default): every event of fw.lcmlog as /fw/<CHANNEL> and of
run.lcmlog as /bus/<CHANNEL>, JSON messages with one JSON Schema per LCM type (field
descriptions carry the SI units of lcmtypes/*.lcm), and /scene, foxglove.SceneUpdate at
--scene-rate Hz (default 30; 0 = none) with the robot, its proxies, the human capsules coloured by
supervisor mode, the simulated person and the witness segment, for Foxglove's 3D panel (frame
"world"). After writing, the file is read back with the mcap reader and every channel's message
count is checked against what was written. Prints one line 'mcap: FILE N messages on K channels';
errors end with 'export: error: ...' and exit status 2.
"""

import argparse
import os
import sys

TOOL = "export"


def parser():
    p = argparse.ArgumentParser(prog=TOOL, description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__.split("\n\n", 2)[2])
    sub = p.add_subparsers(dest="format", required=True)
    m = sub.add_parser("mcap", help="MCAP for Foxglove")
    m.add_argument("run", nargs="?", metavar="RUN_DIR", help="make-run directory")
    m.add_argument("--fw", metavar="LOG", help="flight record (instead of RUN_DIR)")
    m.add_argument("--bus", metavar="LOG", help="bus log (instead of RUN_DIR)")
    m.add_argument("--scenario", metavar="FILE", help="scenario INI (default RUN_DIR/scenario.ini or the manifest's)")
    m.add_argument("--out", metavar="FILE", help="MCAP file (default RUN_DIR/run.mcap)")
    m.add_argument("--scene-rate", type=float, default=30.0, metavar="HZ", help="/scene rate (0: no scene)")
    m.add_argument("--fwcli", metavar="PATH", help="fwcli binary (default $FWCLI or build/bin/fwcli)")
    return p


def read_back(path):
    """{topic: messages} from the file's summary (statistics), checked against a full read."""
    from mcap.reader import make_reader
    with open(path, "rb") as f:
        r = make_reader(f)
        summary = r.get_summary()
        stats = summary.statistics.channel_message_counts
        by_id = {cid: ch.topic for cid, ch in summary.channels.items()}
        counted = {}
        for _schema, ch, _msg in r.iter_messages():
            counted[ch.topic] = counted.get(ch.topic, 0) + 1
    listed = {by_id[cid]: n for cid, n in stats.items()}
    if listed != counted:
        raise ValueError(f"{path}: summary statistics {listed} != messages read {counted}")
    return counted


def main(argv=None):
    a = parser().parse_args(argv)
    from . import mcap_out
    if a.run:
        if not os.path.isdir(a.run):
            raise OSError(f"{a.run}: not a run directory")
        fw = a.fw or os.path.join(a.run, "fw.lcmlog")
        bus = a.bus or os.path.join(a.run, "run.lcmlog")
        sc = a.scenario or os.path.join(a.run, "scenario.ini")
        bus = bus if os.path.exists(bus) else None
        sc = sc if os.path.exists(sc) else None
        out = a.out or os.path.join(a.run, "run.mcap")
    else:
        if not (a.fw or a.bus) or not a.out:
            raise ValueError("give RUN_DIR, or --fw/--bus LOG and --out FILE")
        fw, bus, sc, out = a.fw, a.bus, a.scenario, a.out
    res = mcap_out.export(out, fw_log=fw, bus_log=bus, scenario=sc, scene_rate_hz=a.scene_rate if fw else 0,
                          fwcli=a.fwcli)
    back = read_back(out)
    if back != res["messages"]:
        raise ValueError(f"{out}: read back {back}, wrote {res['messages']}")
    for k, n in sorted(res["skipped"].items()):
        sys.stderr.write(f"{TOOL}: skipped {n} events of {k} (no LCM type)\n")
    print(f"mcap: {out} {sum(back.values())} messages on {len(back)} channels")
    return 0


def run_tool(argv):
    try:
        return main(argv)
    except (ValueError, OSError, KeyError) as e:
        sys.stderr.write(f"{TOOL}: error: {e}\n")
        return 2


if __name__ == "__main__":
    sys.exit(run_tool(sys.argv[1:]))

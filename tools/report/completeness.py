"""Is a run's record complete? Counts what is missing from each log, never guesses.

- The firmware's flight record (fw.lcmlog, written by fw_host): every FW_INPUT_VERDICT carries
  record_seq, the number of record events before it; the final RECORD_STATUS carries the events
  offered in all and the recorder's own drops. Missing = record_seq jumps + (offered - seen at
  the end); no final RECORD_STATUS means the record was not finished (lost is then unknown,
  reported as at least 1).
- The bus log (run.lcmlog, lcm-logger): the periodic channels (PANDA_STATUS, PANDA_COMMAND,
  FW_TELEMETRY, SIM_TRUTH) step their utime by the period on every message; a step of k periods
  means k - 1 messages of that channel are missing.

    python -m report.completeness LOG [--bus]      one line 'lost=N' and the gaps, exit 1 if N > 0
"""

import argparse
import sys
from dataclasses import dataclass, field

import numpy as np

PERIODIC = ("PANDA_STATUS", "PANDA_COMMAND", "FW_TELEMETRY", "SIM_TRUTH")
UNCOUNTED = ("RUN_MANIFEST", "RECORD_STATUS")  # written by the recorder itself, not through its ring


@dataclass
class Gap:
    events: int       # missing events (a lower bound when exact is False)
    utime_a: int      # [us] controller/sim time before the gap
    utime_b: int      # [us] controller/sim time after it
    where: str        # channel, or "record"
    exact: bool = True

    def text(self):
        n = f"{self.events}" if self.exact else f">= {self.events}"
        return f"{n} {self.where} events missing between utime {self.utime_a} and {self.utime_b}"


@dataclass
class Completeness:
    log: str
    kind: str                       # "record" or "bus"
    lost: int = 0                   # missing events in all
    recorder_dropped: int = 0       # of which the recorder said it dropped (ring full)
    finished: bool = True           # record: a final RECORD_STATUS is present
    gaps: list = field(default_factory=list)
    events: int = 0

    def as_dict(self):
        return {"log": self.log, "kind": self.kind, "lost": self.lost, "recorder_dropped": self.recorder_dropped,
                "finished": self.finished, "events": self.events, "gaps": [g.text() for g in self.gaps]}

    def line(self):
        if self.lost == 0 and self.finished:
            return f"{self.log}: complete ({self.events} events)"
        first = self.gaps[0].text() if self.gaps else "the record ends without its final RECORD_STATUS"
        more = f" ({len(self.gaps)} gaps)" if len(self.gaps) > 1 else ""
        return f"{self.log}: INCOMPLETE, lost={self.lost}: {first}{more}"


def check_record(path):
    """Completeness of fw_host's flight record."""
    import lcm
    from hrc import lcmt_input_verdict, lcmt_record_status

    c = Completeness(path, "record", finished=False)
    seen = 0
    last_utime = 0
    final_offered = None
    for ev in lcm.EventLog(path, "r"):
        c.events += 1
        if ev.channel in UNCOUNTED:
            if ev.channel == "RECORD_STATUS":
                s = lcmt_record_status.decode(ev.data)
                if s.why == s.WHY_GAP:
                    c.recorder_dropped += s.gap_events
                elif s.why == s.WHY_FINAL:
                    final_offered = s.offered_events
                    c.finished = True
            continue
        if ev.channel == "FW_INPUT_VERDICT":
            v = lcmt_input_verdict.decode(ev.data)
            if v.record_seq > seen:
                c.gaps.append(Gap(v.record_seq - seen, last_utime, v.utime, "record"))
                seen = v.record_seq
            last_utime = v.utime
        seen += 1
    if final_offered is not None and final_offered > seen:
        c.gaps.append(Gap(final_offered - seen, last_utime, last_utime, "record"))
    c.lost = sum(g.events for g in c.gaps)
    if not c.finished:
        c.gaps.append(Gap(1, last_utime, last_utime, "record (end missing)", exact=False))
        c.lost = max(c.lost + 1, 1)
    return c


def check_bus(path, channels=PERIODIC):
    """Completeness of a bus log from the utime steps of its periodic channels."""
    import lcm
    from drake import lcmt_panda_command, lcmt_panda_status
    from hrc import lcmt_fw_telemetry, lcmt_sim_truth

    types = {"PANDA_STATUS": lcmt_panda_status, "PANDA_COMMAND": lcmt_panda_command,
             "FW_TELEMETRY": lcmt_fw_telemetry, "SIM_TRUTH": lcmt_sim_truth}
    fps = {ch: types[ch]._get_packed_fingerprint() for ch in channels}
    utimes = {ch: [] for ch in channels}
    c = Completeness(path, "bus")
    for ev in lcm.EventLog(path, "r"):
        c.events += 1
        if ev.channel in utimes and ev.data[:8] == fps[ev.channel]:
            # utime is the first field of every one of these types: big-endian int64 after the fingerprint
            utimes[ev.channel].append(int.from_bytes(ev.data[8:16], "big", signed=True))
    for ch, u in utimes.items():
        if len(u) < 3:
            continue
        u = np.asarray(u, dtype=np.int64)
        steps = np.diff(u)
        pos = steps[steps > 0]
        if pos.size == 0:
            continue
        step = int(np.median(pos))  # the channel's period [us]
        for i in np.nonzero(steps > step * 3 // 2)[0]:
            k = int(round(steps[i] / step)) - 1
            c.gaps.append(Gap(k, int(u[i]), int(u[i + 1]), ch))
    c.lost = sum(g.events for g in c.gaps)
    return c


def main(argv=None):
    p = argparse.ArgumentParser(prog="report.completeness", description=__doc__.split("\n\n")[0])
    p.add_argument("log")
    p.add_argument("--bus", action="store_true", help="the log is a bus log (lcm-logger), not a flight record")
    a = p.parse_args(argv)
    c = check_bus(a.log) if a.bus else check_record(a.log)
    print(c.line())
    for g in c.gaps[1:]:
        print("  " + g.text())
    print(f"lost={c.lost}")
    return 1 if (c.lost or not c.finished) else 0


if __name__ == "__main__":
    sys.exit(main())

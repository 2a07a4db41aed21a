"""Per-channel statistics: count, rate, last message; for a whole log or a live bus.

Rates of a log are measured on the messages' own clock (their leading utime field, which for
this project's types is the simulation time of a lockstep run) when every message of the
channel has one and they never decrease: a lockstep run plays faster than real time, so its receive
timestamps say nothing about the 1 kHz the firmware ran at. Live, and for channels without a
usable utime, the receive times are used."""

import bisect

from .lcmtypes_table import decode, named, type_name, utime_of


class Channel:
    """One channel: every event time [s] (log time or receive time) and the last payload."""

    def __init__(self, name):
        self.name = name
        self.times = []       # [s]
        self.utimes = []      # [s] the messages' own utime (None where there is none)
        self.payloads = []    # kept only when the caller needs seeking (keep_all)
        self.last = None
        self.bytes = 0

    def add(self, t, data, keep_all, utime=None):
        self.times.append(t)
        self.utimes.append(utime)
        self.bytes += len(data)
        self.last = data
        if keep_all:
            self.payloads.append(data)

    def count_at(self, t_cursor=None):
        if t_cursor is None:
            return len(self.times)
        return bisect.bisect_right(self.times, t_cursor)

    def utime_clock(self):
        """True if every message has a utime, they never decrease and they span some time: rates
        on that clock."""
        u = self.utimes
        return (len(u) >= 2 and all(x is not None for x in u) and all(b >= a for a, b in zip(u, u[1:]))
                and u[-1] > u[0])

    def rate_at(self, t_cursor=None, window=None, clock=None):
        """[Hz] mean rate over the whole span (window None) or over the last `window` seconds of
        receive time; measured on the messages' utime when clock is True (default: utime_clock())."""
        n = self.count_at(t_cursor)
        if n < 2:
            return 0.0
        use_u = self.utime_clock() if clock is None else clock
        t_end = self.times[n - 1] if t_cursor is None else t_cursor
        first = 0 if window is None else bisect.bisect_left(self.times, t_end - window)
        if use_u:
            k = n - first
            span = self.utimes[n - 1] - self.utimes[first]
            return (k - 1) / span if (k >= 2 and span > 0) else 0.0
        if window is None:
            span = self.times[n - 1] - self.times[0]
            return (n - 1) / span if span > 0 else 0.0
        return (n - first) / window

    def payload_at(self, t_cursor=None):
        if t_cursor is None or not self.payloads:
            return self.last
        n = self.count_at(t_cursor)
        return self.payloads[n - 1] if n > 0 else None


class Bus:
    """All channels seen, in order of first appearance."""

    def __init__(self, table, keep_all=False, use_utime=False):
        self.table = table
        self.keep_all = keep_all
        self.use_utime = use_utime  # rates on the messages' utime (a log), else receive time
        self.channels = {}
        self.t0 = None
        self.t1 = None

    def add(self, channel, t, data, utime=None):
        ch = self.channels.get(channel)
        if ch is None:
            ch = self.channels[channel] = Channel(channel)
        ch.add(t, data, self.keep_all, utime)
        self.t0 = t if self.t0 is None else min(self.t0, t)
        self.t1 = t if self.t1 is None else max(self.t1, t)

    def summary(self, t_cursor=None, window=None, with_last=True):
        """[{name, type, count, rate_hz, bytes, last}] sorted by channel name."""
        out = []
        for name in sorted(self.channels):
            ch = self.channels[name]
            data = ch.payload_at(t_cursor)
            cls, msg = decode(self.table, data) if data is not None else (None, None)
            use_u = self.use_utime and ch.utime_clock()
            row = {"name": name, "type": type_name(cls) if cls else None, "count": ch.count_at(t_cursor),
                   "rate_hz": round(ch.rate_at(t_cursor, window, use_u), 3), "rate_clock": "utime" if use_u else "receive",
                   "bytes": ch.bytes}
            if with_last:
                row["last"] = named(msg) if msg is not None else None
            out.append(row)
        return out


def read_log(path, table, keep_all=False):
    """A Bus filled from an LCM log file (times = the log's receive timestamps [s])."""
    import lcm

    try:
        log = lcm.EventLog(path, "r")
    except (IOError, OSError) as e:
        raise OSError(f"{path}: cannot open LCM log ({e})")
    bus = Bus(table, keep_all, use_utime=True)
    try:
        for ev in log:
            bus.add(ev.channel, ev.timestamp * 1e-6, ev.data, utime_of(table, ev.data))
    except (IOError, OSError, ValueError) as e:
        raise ValueError(f"{path}: unreadable log after {sum(len(c.times) for c in bus.channels.values())} "
                         f"events ({e})")
    finally:
        log.close()
    return bus

"""The curses view of spy: a channel table and the selected channel's last message.

Keys: space pause/resume, left/right seek -/+1 s (a log; with shift or PgUp/PgDn 10 s),
up/down select a channel, Home/End jump to the start/end of a log, q quit."""

import curses
import time

from .lcmtypes_table import decode, named, type_name

KEYS = "space pause  <-/-> seek 1 s  PgUp/PgDn 10 s  up/down select  q quit"


def _fmt(v, width):
    if isinstance(v, float):
        s = f"{v:.6g}"
    elif isinstance(v, list):
        s = "[" + ", ".join(_fmt(x, 20) for x in v[:12]) + (", ..." if len(v) > 12 else "") + "]"
    else:
        s = str(v)
    return s if len(s) <= width else s[: max(0, width - 3)] + "..."


class View:
    def __init__(self, bus, source, log_mode, paused, rate_window=1.0):
        self.bus, self.source, self.log_mode = bus, source, log_mode
        self.paused, self.window = paused, rate_window
        self.cursor = bus.t0 if (log_mode and bus.t0 is not None) else None
        self.selected = 0
        self.last_wall = time.monotonic()

    def advance(self):
        """Move the log cursor at real-time speed while playing."""
        now = time.monotonic()
        dt, self.last_wall = now - self.last_wall, now
        if self.log_mode and not self.paused and self.cursor is not None:
            self.cursor = min(self.bus.t1, self.cursor + dt)

    def seek(self, ds):
        if self.log_mode and self.cursor is not None:
            self.cursor = max(self.bus.t0, min(self.bus.t1, self.cursor + ds))

    def draw(self, scr):
        scr.erase()
        h, w = scr.getmaxyx()
        state = "PAUSED" if self.paused else ("playing" if self.log_mode else "live")
        where = ""
        if self.cursor is not None:
            where = f"  t = {self.cursor - self.bus.t0:8.3f} / {self.bus.t1 - self.bus.t0:.3f} s"
        scr.addnstr(0, 0, f"spy: {self.source}  [{state}]{where}", w - 1, curses.A_BOLD)
        scr.addnstr(1, 0, KEYS, w - 1, curses.A_DIM)
        t_now = self.cursor if self.log_mode else time.monotonic()
        rows = self.bus.summary(t_now, self.window, with_last=False)
        scr.addnstr(3, 0, f"{'channel':<20} {'type':<28} {'count':>9} {'rate [Hz]':>10}", w - 1, curses.A_UNDERLINE)
        self.selected = max(0, min(self.selected, len(rows) - 1))
        for i, r in enumerate(rows[: max(0, h - 8)]):
            attr = curses.A_REVERSE if i == self.selected else curses.A_NORMAL
            line = f"{r['name']:<20.20} {str(r['type'] or '?'):<28.28} {r['count']:>9} {r['rate_hz']:>10.1f}"
            scr.addnstr(4 + i, 0, line, w - 1, attr)
        top = 5 + min(len(rows), max(0, h - 8))
        if rows and top < h - 1:
            ch = self.bus.channels[rows[self.selected]["name"]]
            data = ch.payload_at(t_now)
            cls, msg = decode(self.bus.table, data) if data is not None else (None, None)
            title = f"last {rows[self.selected]['name']} ({type_name(cls) if cls else 'unknown type'})"
            scr.addnstr(top, 0, title, w - 1, curses.A_BOLD)
            fields = named(msg) if msg is not None else {}
            for j, (k, v) in enumerate(fields.items()):
                y = top + 1 + j // 2
                x = 0 if j % 2 == 0 else w // 2
                if y >= h - 1:
                    break
                scr.addnstr(y, x, f"{k:>22} {_fmt(v, w // 2 - 25)}", w // 2 - 1)
        scr.refresh()

    def key(self, c):
        """False to quit."""
        if c in (ord("q"), ord("Q"), 27):
            return False
        if c == ord(" "):
            self.paused = not self.paused
        elif c == curses.KEY_LEFT:
            self.seek(-1.0)
        elif c == curses.KEY_RIGHT:
            self.seek(1.0)
        elif c in (curses.KEY_PPAGE, curses.KEY_SLEFT):
            self.seek(-10.0)
        elif c in (curses.KEY_NPAGE, curses.KEY_SRIGHT):
            self.seek(10.0)
        elif c == curses.KEY_HOME:
            self.seek(-1e12)
        elif c == curses.KEY_END:
            self.seek(1e12)
        elif c == curses.KEY_UP:
            self.selected -= 1
        elif c == curses.KEY_DOWN:
            self.selected += 1
        return True


def run(view, poll=None, refresh_s=0.1):
    """Run the view until q. poll(timeout_ms) feeds live messages (None for a log)."""

    def loop(scr):
        curses.curs_set(0)
        scr.nodelay(True)
        scr.keypad(True)
        while True:
            if poll is not None:
                t_end = time.monotonic() + refresh_s
                while time.monotonic() < t_end:
                    poll(int(1000 * refresh_s))
            else:
                time.sleep(refresh_s)
            if not view.paused:
                view.advance()
            else:
                view.last_wall = time.monotonic()
            if not view.paused or poll is None:
                view.draw(scr)
            c = scr.getch()
            while c != -1:
                if not view.key(c):
                    return
                view.draw(scr)
                c = scr.getch()

    curses.wrapper(loop)

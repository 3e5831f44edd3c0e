#!/usr/bin/env python3
"""tests/bench/sessions.py - what N students at N full-screen free benches
cost one server, for `make bench` (tests/bench.sh):

  sessions.py [--sessions N] [--seconds W] [--keys KEYS] [--every S] -- PROGRAM [ARGS...]

starts N copies of PROGRAM (benchtop --new free), each in a pseudo-terminal
of its own at 80x24 (TERM=xterm-256color) with a home and data directory of
its own, as N students logged in would be.  Once each has drawn its screen
it is typed KEYS (":release 20" and Enter), and again every S seconds
through the window, so that the trace is being written the whole time (one
release fills the paper in 6 s; a bench whose paper is full only ticks its
clock).  Then, over W seconds of wall time, it measures for each session:

  cpu_pct     its CPU (the run time of all its threads, /proc/PID/task/*/
              schedstat) as a share of one core, and engine_cpu_pct that of
              the engine thread alone (the rest is the screen's);
  wakes_s     its threads' context switches per second (/proc/PID/task/*/
              status), and engine_wakes_s those of the engine thread alone;
  bytes_s     what it sent to its terminal per second, and writes_s in how
              many write calls (/proc/PID/io): each one wakes sshd;
  realtime    the simulated time the bench shows on its title row ("t 12.3
              s") at the end of the window less the one at the start, over
              the wall time between them: 1.00 keeps real time.  The screens
              are rebuilt after the run from the bytes each session sent, by
              the small terminal emulator below, at the byte each session
              had sent when the window opened and when it closed.
  animating   whether the screen at the window's end says the stylus is
              writing (a trace under way).

It prints the medians (and the worst realtime) on one line of key=value
figures, with the total CPU of all sessions and the harness's own.  Every
process it starts it ends (SIGTERM, then SIGKILL), and it removes its
directories.
"""
import argparse, fcntl, os, pty, re, selectors, shutil, signal, struct, sys, tempfile, termios, time

ROWS, COLS = 24, 80
HZ = os.sysconf("SC_CLK_TCK")


def unescape(s):
    return s.encode().decode("unicode_escape").encode()


def threads(pid):
    """(CPU seconds of all PID's threads, of its engine thread alone, their
    context switches, the engine thread's), or None once it is gone.  The
    CPU is the scheduler's own count in nanoseconds (/proc/PID/task/*/
    schedstat): utime and stime come in ticks of 10 ms, and a session at
    0.3 % of a core earns only 6 of them in 20 s, too coarse to tell 0.3
    from 0.4.  benchtop's threads live as long as its screen, so no time is
    lost with a thread that ended."""
    cpu = engine_cpu = total = engine = 0
    try:
        tids = os.listdir(f"/proc/{pid}/task")
    except OSError:
        return None
    for tid in tids:
        try:
            with open(f"/proc/{pid}/task/{tid}/comm") as f:
                comm = f.read().strip()
            with open(f"/proc/{pid}/task/{tid}/schedstat") as f:
                ns = int(f.read().split()[0])
            cs = 0
            with open(f"/proc/{pid}/task/{tid}/status") as f:
                for line in f:
                    if line.startswith(("voluntary_ctxt_switches", "nonvoluntary_ctxt_switches")):
                        cs += int(line.split()[1])
        except (OSError, ValueError, IndexError):
            continue
        cpu += ns / 1e9
        total += cs
        if comm == "bt-engine":
            engine_cpu += ns / 1e9
            engine += cs
    return cpu, engine_cpu, total, engine


def writes(pid):
    """The write system calls PID has made (/proc/PID/io syscw): what the
    terminal, and sshd behind it, is woken for."""
    try:
        with open(f"/proc/{pid}/io") as f:
            for line in f:
                if line.startswith("syscw:"):
                    return int(line.split()[1])
    except OSError:
        pass
    return None


class Screen:
    """Enough of xterm to follow what ncurses sends it: text, cursor
    motion, erasing, inserting and deleting, scrolling regions, REP."""

    TOKEN = re.compile(rb"\x1b\[([?>=!]?)([0-9;]*)([ -/]*)([@-~])|\x1b\][^\x07\x1b]*(?:\x07|\x1b\\)"
                       rb"|\x1b[()*+].|\x1b[^\[\]()*+]|[\x00-\x1f\x7f]|[^\x00-\x1f\x7f\x1b]+", re.S)

    def __init__(self):
        self.g = [[" "] * COLS for _ in range(ROWS)]
        self.r = self.c = 0
        self.top, self.bot = 0, ROWS - 1
        self.wrap = False
        self.last = " "
        self.saved = (0, 0)
        self.tail = b""

    def scroll_up(self, n=1, top=None):
        top = self.top if top is None else top
        for _ in range(n):
            del self.g[top]
            self.g.insert(self.bot, [" "] * COLS)

    def scroll_down(self, n=1, top=None):
        top = self.top if top is None else top
        for _ in range(n):
            del self.g[self.bot]
            self.g.insert(top, [" "] * COLS)

    def put(self, text):
        for ch in text:
            if self.wrap:
                self.c = 0
                self.wrap = False
                self.lf()
            self.g[self.r][self.c] = ch
            self.last = ch
            if self.c == COLS - 1:
                self.wrap = True
            else:
                self.c += 1

    def lf(self):
        if self.r == self.bot:
            self.scroll_up()
        elif self.r < ROWS - 1:
            self.r += 1

    def csi(self, priv, params, final):
        ps = [int(p) if p else 0 for p in params.split(";")] if params else []
        p1 = ps[0] if ps and ps[0] else 1
        z = ps[0] if ps else 0
        r, c = self.r, self.c
        self.wrap = False
        if priv:
            return
        if final in "Hf":
            self.r = min(max((ps[0] if ps and ps[0] else 1) - 1, 0), ROWS - 1)
            self.c = min(max((ps[1] if len(ps) > 1 and ps[1] else 1) - 1, 0), COLS - 1)
        elif final == "A":
            self.r = max(r - p1, 0)
        elif final in "Be":
            self.r = min(r + p1, ROWS - 1)
        elif final in "Ca":
            self.c = min(c + p1, COLS - 1)
        elif final == "D":
            self.c = max(c - p1, 0)
        elif final == "E":
            self.r, self.c = min(r + p1, ROWS - 1), 0
        elif final == "F":
            self.r, self.c = max(r - p1, 0), 0
        elif final in "G`":
            self.c = min(p1 - 1, COLS - 1)
        elif final == "d":
            self.r = min(p1 - 1, ROWS - 1)
        elif final == "K":
            row = self.g[r]
            a, b = {0: (c, COLS), 1: (0, c + 1), 2: (0, COLS)}.get(z, (c, COLS))
            row[a:b] = [" "] * (b - a)
        elif final == "J":
            if z == 0:
                self.g[r][c:] = [" "] * (COLS - c)
                for i in range(r + 1, ROWS):
                    self.g[i] = [" "] * COLS
            elif z == 1:
                for i in range(r):
                    self.g[i] = [" "] * COLS
                self.g[r][:c + 1] = [" "] * (c + 1)
            else:
                self.g = [[" "] * COLS for _ in range(ROWS)]
        elif final == "X":
            n = min(p1, COLS - c)
            self.g[r][c:c + n] = [" "] * n
        elif final == "P":
            row = self.g[r]
            n = min(p1, COLS - c)
            del row[c:c + n]
            row.extend([" "] * n)
        elif final == "@":
            row = self.g[r]
            n = min(p1, COLS - c)
            row[c:c] = [" "] * n
            del row[COLS:]
        elif final == "L":
            if self.top <= r <= self.bot:
                self.scroll_down(p1, top=r)
        elif final == "M":
            if self.top <= r <= self.bot:
                self.scroll_up(p1, top=r)
        elif final == "S":
            self.scroll_up(p1)
        elif final == "T":
            self.scroll_down(p1)
        elif final == "r":
            self.top = (ps[0] if ps and ps[0] else 1) - 1
            self.bot = (ps[1] if len(ps) > 1 and ps[1] else ROWS) - 1
            self.r = self.c = 0
        elif final == "b":
            self.put(self.last * p1)

    def feed(self, data):
        data = self.tail + data
        self.tail = b""
        pos = 0
        for m in self.TOKEN.finditer(data):
            if m.start() != pos:  # a sequence cut short: the rest comes next time
                break
            pos = m.end()
            tok = m.group(0)
            if m.group(4) is not None:
                self.csi(m.group(1).decode(), m.group(2).decode(), m.group(4).decode())
            elif tok[0] == 0x1b:
                if len(tok) == 1:
                    break
                k = tok[1:2]
                self.wrap = False
                if k == b"7":
                    self.saved = (self.r, self.c)
                elif k == b"8":
                    self.r, self.c = self.saved
                elif k == b"M":
                    if self.r == self.top:
                        self.scroll_down()
                    elif self.r > 0:
                        self.r -= 1
                elif k == b"D":
                    self.lf()
                elif k == b"E":
                    self.c = 0
                    self.lf()
                elif k == b"c":
                    self.__init__()
            elif tok[0] < 0x20 or tok[0] == 0x7f:
                if tok == b"\r":
                    self.c, self.wrap = 0, False
                elif tok == b"\n":
                    self.wrap = False
                    self.lf()
                elif tok == b"\b":
                    self.c, self.wrap = max(self.c - 1, 0), False
                elif tok == b"\t":
                    self.c = min((self.c // 8 + 1) * 8, COLS - 1)
            else:
                text = tok.decode("utf-8", "ignore")
                if m.end() == len(data) and tok[-1] >= 0x80:
                    # a character cut between two reads: keep its bytes
                    k = len(tok) - 1
                    while k > 0 and 0x80 <= tok[k] < 0xc0:
                        k -= 1
                    need = 2 if tok[k] < 0xe0 else 3 if tok[k] < 0xf0 else 4
                    if len(tok) - k < need:
                        text = tok[:k].decode("utf-8", "ignore")
                        pos = m.start() + k
                self.put(text)
        self.tail = data[pos:]

    def row(self, i):
        return "".join(self.g[i])

    def text(self):
        return "\n".join(self.row(i) for i in range(ROWS))


SIM_T = re.compile(r"\bt +([0-9]+(?:\.[0-9]+)?) s\b")


def sim_time(screen):
    m = SIM_T.search(screen.row(0))
    return float(m.group(1)) if m else None


class Session:
    def __init__(self, cmd, root, i):
        self.home = os.path.join(root, f"s{i}")
        os.mkdir(self.home)
        pid, fd = pty.fork()
        if pid == 0:
            os.environ.update(TERM="xterm-256color", LINES=str(ROWS), COLUMNS=str(COLS),
                              HOME=self.home, XDG_DATA_HOME=self.home)
            try:
                os.execvp(cmd[0], cmd)
            except OSError as e:
                print(f"sessions.py: cannot run {cmd[0]}: {e}", file=sys.stderr)
            os._exit(127)
        fcntl.ioctl(fd, termios.TIOCSWINSZ, struct.pack("HHHH", ROWS, COLS, 0, 0))
        os.set_blocking(fd, False)
        self.pid, self.fd = pid, fd
        self.out = bytearray()
        self.gone = False
        self.typed = None  # when the keys were last typed

    def read(self):
        try:
            data = os.read(self.fd, 65536)
        except BlockingIOError:
            return
        except OSError:
            data = b""
        if not data:
            self.gone = True
        self.out += data

    def type(self, keys):
        try:
            os.write(self.fd, keys)
        except OSError:
            pass


def median(xs):
    xs = sorted(x for x in xs if x is not None)
    return xs[(len(xs) - 1) // 2] if xs else float("nan")


def run(a, cmd):
    root = tempfile.mkdtemp(prefix="bt-sessions.")
    sel = selectors.DefaultSelector()
    sessions = []
    keys = unescape(a.keys)

    def pump(seconds):
        end = time.monotonic() + seconds
        while True:
            left = end - time.monotonic()
            if left <= 0:
                return
            for key, _ in sel.select(left):
                s = key.data
                s.read()
                if s.gone:
                    sel.unregister(s.fd)

    try:
        # Started a few at a time, as students log in, not all in one burst.
        for i in range(a.sessions):
            s = Session(cmd, root, i)
            sessions.append(s)
            sel.register(s.fd, selectors.EVENT_READ, s)
            if i % 10 == 9:
                pump(0.05)
        deadline = time.monotonic() + 10 + a.sessions * 0.02
        while time.monotonic() < deadline and not all(s.out or s.gone for s in sessions):
            pump(0.1)
        pump(0.5)
        # Each types its keys, spread over a second.
        spread = 1.0 / max(len(sessions), 1)
        for s in sessions:
            s.type(keys)
            s.typed = time.monotonic()
            pump(spread)
        pump(a.warmup)
        at0 = []
        for s in sessions:
            at0.append((len(s.out), threads(s.pid), writes(s.pid)))
        w0 = time.monotonic()
        me0 = os.times()
        end = w0 + a.seconds
        while True:
            now = time.monotonic()
            if now >= end:
                break
            for s in sessions:
                if a.every > 0 and now - s.typed >= a.every:
                    s.type(keys)
                    s.typed = now
            pump(min(0.05, end - now))
        at1 = []
        for s in sessions:
            at1.append((len(s.out), threads(s.pid), writes(s.pid)))
        w1 = time.monotonic()
        me1 = os.times()
    finally:
        for s in sessions:
            try:
                os.kill(s.pid, signal.SIGTERM)
            except ProcessLookupError:
                pass
        end = time.monotonic() + 10
        left = {s.pid: s for s in sessions}
        while left and time.monotonic() < end:
            for pid in list(left):
                try:
                    if os.waitpid(pid, os.WNOHANG)[0]:
                        del left[pid]
                except ChildProcessError:
                    del left[pid]
            for s in sessions:  # let them write their last frames
                if not s.gone:
                    s.read()
            time.sleep(0.05)
        for pid in left:
            try:
                os.kill(pid, signal.SIGKILL)
                os.waitpid(pid, 0)
            except (ProcessLookupError, ChildProcessError):
                pass
        for s in sessions:
            os.close(s.fd)
        shutil.rmtree(root, ignore_errors=True)

    wall = w1 - w0
    rows = []
    for s, (b0, t0_, y0), (b1, t1_, y1) in zip(sessions, at0, at1):
        c0, e0, x0 = (t0_[0], t0_[1], t0_[2:]) if t0_ else (None, None, None)
        c1, e1, x1 = (t1_[0], t1_[1], t1_[2:]) if t1_ else (None, None, None)
        scr = Screen()
        scr.feed(bytes(s.out[:b0]))
        t0 = sim_time(scr)
        scr.feed(bytes(s.out[b0:b1]))
        t1 = sim_time(scr)
        rt = (t1 - t0) / wall if t0 is not None and t1 is not None else None
        cpu = (c1 - c0) / wall * 100 if c0 is not None and c1 is not None else None
        ecpu = (e1 - e0) / wall * 100 if e0 is not None and e1 is not None else None
        wr = (y1 - y0) / wall if y0 is not None and y1 is not None else None
        wk = (x1[0] - x0[0]) / wall if x0 and x1 else None
        ek = (x1[1] - x0[1]) / wall if x0 and x1 else None
        rows.append(dict(cpu=cpu, ecpu=ecpu, writes=wr, wakes=wk, engine=ek, bytes=(b1 - b0) / wall, rt=rt,
                         anim="stylus writing" in scr.text(), screen=scr.text()))
    if a.show:
        print(rows[0]["screen"], file=sys.stderr)
    cpus = [r["cpu"] for r in rows if r["cpu"] is not None]
    rts = [r["rt"] for r in rows if r["rt"] is not None]
    kept = sum(1 for x in rts if abs(x - 1) <= a.tolerance)
    me = (me1.user + me1.system - me0.user - me0.system) / wall * 100
    print(f"sessions={len(rows)} window_s={wall:.1f} "
          f"cpu_pct_median={median(cpus):.2f} cpu_pct_total={sum(cpus):.1f} "
          f"engine_cpu_pct_median={median(r['ecpu'] for r in rows if r['ecpu'] is not None):.2f} "
          f"wakes_per_s_median={median(r['wakes'] for r in rows):.1f} "
          f"engine_wakes_per_s_median={median(r['engine'] for r in rows):.1f} "
          f"bytes_per_s_median={median(r['bytes'] for r in rows):.0f} "
          f"writes_per_s_median={median(r['writes'] for r in rows if r['writes'] is not None):.1f} "
          f"realtime_median={median(rts):.3f} realtime_worst={max(rts, key=lambda x: abs(x - 1)) if rts else float('nan'):.3f} "
          f"kept_realtime={kept}/{len(rows)} animating={sum(r['anim'] for r in rows)}/{len(rows)} "
          f"harness_cpu_pct={me:.1f}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sessions", type=int, default=30)
    ap.add_argument("--seconds", type=float, default=20.0)
    ap.add_argument("--warmup", type=float, default=2.0)
    ap.add_argument("--keys", default=":release 20\\r")
    ap.add_argument("--every", type=float, default=5.0)
    ap.add_argument("--tolerance", type=float, default=0.02,
                    help="how far from 1 a session's simulated over wall time may be and keep real time")
    ap.add_argument("--show", action="store_true", help="print the first session's last screen on stderr")
    ap.add_argument("cmd", nargs=argparse.REMAINDER)
    a = ap.parse_args()
    cmd = a.cmd[1:] if a.cmd and a.cmd[0] == "--" else a.cmd
    if not cmd:
        ap.error("no program given")
    run(a, cmd)


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""tests/bench/screen_probe.py - two figures of the bench screen that
ttymeter does not give, for `make bench` (tests/bench.sh):

  screen_probe.py idle SECONDS [--first KEYS RUN_S] -- PROGRAM [ARGS...]
      types KEYS and lets the bench run RUN_S seconds (a motor started,
      say), pauses the bench (Space), then counts over SECONDS the CPU time and
      the wake-ups (context switches) of all its threads, each thread
      apart: what a paused bench costs a class server.

  screen_probe.py stall SECONDS -- PROGRAM [ARGS...]
      pauses the bench, takes a reading (so that the next autosave has
      something to write), opens the command line and types into it one
      key at a time, each as soon as the last one has been echoed, for
      SECONDS; prints the longest and the median wait for an echo, and how
      many autosaves were written meanwhile.  Run on a big session for
      longer than the autosave period, the longest wait is the stall an
      autosave causes.

The program runs in an 80x24 pseudo-terminal; the measuring starts once it
has drawn its first screen and gone quiet.  One line of key=value figures.
"""
import os, pty, select, signal, struct, sys, termios, fcntl, time


def drain(fd, seconds):
    """Reads what the program writes for SECONDS; the bytes read."""
    end = time.monotonic() + seconds
    n = 0
    while True:
        left = end - time.monotonic()
        if left <= 0:
            return n
        r, _, _ = select.select([fd], [], [], left)
        if r:
            try:
                data = os.read(fd, 65536)
            except OSError:
                return n
            if not data:
                return n
            n += len(data)


def settle(fd, quiet=0.3, limit=10.0):
    """Waits until the program has written something and then nothing for
    QUIET seconds (a paused bench draws nothing), at most LIMIT seconds."""
    end = time.monotonic() + limit
    seen = False
    while time.monotonic() < end:
        if drain(fd, quiet) == 0 and seen:
            return
        seen = True


def threads(pid):
    """{tid: (cpu seconds, context switches)} of every thread of pid."""
    hz = os.sysconf("SC_CLK_TCK")
    out = {}
    for tid in os.listdir(f"/proc/{pid}/task"):
        try:
            with open(f"/proc/{pid}/task/{tid}/stat") as f:
                fields = f.read().rsplit(")", 1)[1].split()
            cs = 0
            with open(f"/proc/{pid}/task/{tid}/status") as f:
                for line in f:
                    if line.startswith(("voluntary_ctxt_switches", "nonvoluntary_ctxt_switches")):
                        cs += int(line.split()[1])
            out[tid] = ((int(fields[11]) + int(fields[12])) / hz, cs)
        except OSError:
            pass
    return out


def spawn(cmd):
    pid, fd = pty.fork()
    if pid == 0:
        os.environ["TERM"] = "xterm-256color"
        os.environ["LINES"], os.environ["COLUMNS"] = "24", "80"
        try:
            os.execvp(cmd[0], cmd)
        except OSError as e:
            print(f"screen_probe: cannot run {cmd[0]}: {e}", file=sys.stderr)
            os._exit(127)
    fcntl.ioctl(fd, termios.TIOCSWINSZ, struct.pack("HHHH", 24, 80, 0, 0))
    return pid, fd


def finish(pid, fd):
    """SIGTERM, then read until it has autosaved and gone."""
    try:
        os.kill(pid, signal.SIGTERM)
    except ProcessLookupError:
        pass
    drain(fd, 0.2)
    for _ in range(600):
        done, _ = os.waitpid(pid, os.WNOHANG)
        if done:
            return
        drain(fd, 0.05)
    os.kill(pid, signal.SIGKILL)
    os.waitpid(pid, 0)


def idle(seconds, cmd, first=None):
    pid, fd = spawn(cmd)
    settle(fd)
    if first:
        os.write(fd, first[0].encode().decode("unicode_escape").encode())
        drain(fd, first[1])
    os.write(fd, b" ")
    settle(fd)
    # a screen goes on building frames a little after its last change
    drain(fd, 2.0)
    a = threads(pid)
    t0 = time.monotonic()
    drain(fd, seconds)
    b = threads(pid)
    w = time.monotonic() - t0
    finish(pid, fd)
    per = []
    cpu = wakes = 0.0
    for tid in sorted(b, key=int):
        c0, s0 = a.get(tid, (0.0, 0))
        c, s = b[tid][0] - c0, b[tid][1] - s0
        cpu += c
        wakes += s
        per.append(f"{c * 1000:.0f}ms/{s / w:.1f}")
    print(f"cpu_ms={cpu * 1000:.0f} wakeups_per_s={wakes / w:.1f} "
          f"threads={len(b)} per_thread={','.join(per)} window_s={w:.1f}")


def autosaves():
    """{path: mtime} of the autosaves in $XDG_DATA_HOME/benchtop."""
    d = os.path.join(os.environ.get("XDG_DATA_HOME", ""), "benchtop")
    out = {}
    try:
        for n in os.listdir(d):
            if n.startswith("autosave-") and n.endswith(".bts"):
                out[n] = os.stat(os.path.join(d, n)).st_mtime_ns
    except OSError:
        pass
    return out


def stall(seconds, cmd):
    pid, fd = spawn(cmd)
    settle(fd, limit=30.0)
    os.write(fd, b" ")
    settle(fd)
    os.write(fd, b"r")
    settle(fd)
    os.write(fd, b":")
    settle(fd)
    waits = []
    before = autosaves()
    end = time.monotonic() + seconds
    keys = [b"x", b"\x7f"]
    while time.monotonic() < end:
        k = keys[len(waits) % 2]
        t = time.monotonic()
        os.write(fd, k)
        r, _, _ = select.select([fd], [], [], 5.0)
        if not r:
            waits.append(5.0)
            continue
        waits.append(time.monotonic() - t)
        # the rest of that echo, if it came in pieces
        drain(fd, 0.002)
    after = autosaves()
    finish(pid, fd)
    waits.sort()
    saved = sum(1 for n in after if after[n] != before.get(n))
    print(f"longest_ms={waits[-1] * 1000:.0f} median_ms={waits[len(waits) // 2] * 1000:.1f} "
          f"keys={len(waits)} autosaves_in_window={saved}")


def main():
    a = sys.argv[1:]
    first = None
    if len(a) >= 5 and a[2] == "--first":
        first = (a[3], float(a[4]))
        a = a[:2] + a[5:]
    if len(a) < 4 or a[0] not in ("idle", "stall") or a[2] != "--":
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    if a[0] == "idle":
        idle(float(a[1]), a[3:], first)
    else:
        stall(float(a[1]), a[3:])


if __name__ == "__main__":
    main()

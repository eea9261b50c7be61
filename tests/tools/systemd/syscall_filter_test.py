#!/usr/bin/env python3
"""Every system call a program makes is one its systemd unit lets through (docs/deploy.md).

    syscall_filter_test.py UNIT_FILE firmware ISC_FIRMWARE SIM_TOML CELL_TOML ISC_VISION_SIM
    syscall_filter_test.py UNIT_FILE record   ISC_FIRMWARE SIM_TOML ISC_RECORD

The unit's SystemCallFilter= lines are expanded as systemd does (`systemd-analyze
syscall-filter @group` lists a group; nested groups are expanded): the first line decides
the mode (an allow list, to which systemd adds @default, or a ~deny list), and each later
line adds to or removes from the set, in order. A seccomp filter that refuses a call the
program needs is a program that cannot start under its unit (fchown under ~@privileged was
one: the telemetry ring's group), so the program is run under `strace -f` and every call it
made is checked against the set:

- firmware, twice: isc-firmware --duration 1 on the embedded simulated config, with what
  the cell does switched on: the telemetry ring given a group ([telemetry] shm_group:
  fchown), [realtime] enabled (mlockall, SCHED_FIFO, CPU affinity; refusals allowed), the
  service manager's notify socket and watchdog (sd_notify, from the housekeeping thread);
  then on the cell template (config/bench/cell.toml, hal = "hardware": the real drivers'
  UDP sockets, CAN over UDP, the haptic link authenticated from a key file, the vision
  segment of isc-vision-sim), its peers silent, so it ends in a latched stop. Start-up, the
  loop and the stop sequence are all in the traces.
- record: isc-record draining a running firmware's ring to a CSV file, until the firmware
  stops.

Exit 77 (skipped) without strace or systemd-analyze.
"""
import grp
import os
import re
import shutil
import socket
import subprocess
import sys
import tempfile
import time

unit_file, kind = sys.argv[1], sys.argv[2]
firmware, sim_toml = sys.argv[3], sys.argv[4]
record = sys.argv[5] if kind == "record" else None
cell_toml, vision_sim = (sys.argv[5], sys.argv[6]) if kind == "firmware" else (None, None)

strace = shutil.which("strace")
analyze = shutil.which("systemd-analyze")
if strace is None or analyze is None:
    print(f"skipped: {'strace' if strace is None else 'systemd-analyze'} not installed")
    sys.exit(77)

failures = []


def check(ok, what):
    print(("  ok   " if ok else "  FAIL ") + what)
    if not ok:
        failures.append(what)


_groups = {}


def expand(item, seen=()):
    """A system call name, or a @group expanded recursively (systemd-analyze's own list)."""
    if not item.startswith("@"):
        return {item}
    if item in _groups:
        return _groups[item]
    if item in seen:
        return set()
    out = subprocess.run([analyze, "syscall-filter", "--no-pager", item], capture_output=True, text=True)
    if out.returncode != 0:
        raise SystemExit(f"systemd-analyze syscall-filter {item}: {out.stderr.strip()}")
    calls = set()
    for line in out.stdout.splitlines()[1:]:
        line = line.strip()
        if not line:
            break  # the group's list ends at the first blank line
        if line.startswith("#"):
            continue
        calls |= expand(line, seen + (item,))
    _groups[item] = calls
    return calls


def unit_filter(path):
    """(allow_list, set): the calls allowed (allow_list True) or denied (False)."""
    allow_list = None
    calls = set()
    for raw in open(path):
        line = raw.strip()
        if not line.startswith("SystemCallFilter="):
            continue
        value = line.split("=", 1)[1].strip()
        if not value:  # an empty assignment resets the filter
            allow_list, calls = None, set()
            continue
        invert = value.startswith("~")
        names = set()
        for item in value.lstrip("~").split():
            names |= expand(item.split(":", 1)[0])  # name:errno keeps the name's effect
        if allow_list is None:
            allow_list = not invert
            calls = (expand("@default") | names) if allow_list else names
        elif allow_list:
            calls = calls - names if invert else calls | names
        else:
            calls = calls | names if invert else calls - names
    if allow_list is None:
        raise SystemExit(f"{path}: no SystemCallFilter= line")
    return allow_list, calls


CALL = re.compile(r"^\d+\s+([a-z_][a-z0-9_]*)\(")


def traced_calls(trace_file, names):
    """Adds every system call name in an `strace -f -o` file to names (a call split by
    another thread's is named on its first, `unfinished`, line)."""
    for line in open(trace_file, errors="replace"):
        m = CALL.match(line)
        if m:
            names[m.group(1)] = names.get(m.group(1), 0) + 1
    return names


def config(work, ring, edits, source=None, out="system.toml"):
    text = open(source or sim_toml).read()
    text = re.sub(r'^shm_name = .*$', f'shm_name = "{ring}"', text, count=1, flags=re.M)
    # Time supervision is not the point, and strace slows every call down.
    text = re.sub(r'^stall_limit_ms = .*$', 'stall_limit_ms = 1000', text, flags=re.M)
    text = re.sub(r'^deadline_miss_limit = .*$', 'deadline_miss_limit = 1000', text, flags=re.M)
    for pattern, repl in edits:
        text, n = re.subn(pattern, repl, text, count=1, flags=re.M)
        if n != 1:
            raise SystemExit(f"{source or sim_toml}: no line matches {pattern!r}")
    path = os.path.join(work, out)
    open(path, "w").write(text)
    return path


def wait_for(path, seconds=10.0):
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        if os.path.exists(path):
            return True
        time.sleep(0.01)
    return False


allow_list, filtered = unit_filter(unit_file)
print(f"{os.path.basename(unit_file)}: {'allow list' if allow_list else 'deny list'} of {len(filtered)} calls")

work = tempfile.mkdtemp(prefix=f"isc-syscalls-{kind}-")
ring = f"/isc-syscalls-{kind}-{os.getpid()}"
group = grp.getgrgid(os.getgid()).gr_name
trace = os.path.join(work, "trace")
try:
    cfg = config(work, ring, [
        (r'^(shm_mode = .*)$', f'\\1\nshm_group = "{group}"'),
        (r'^enabled = false(.*)$', 'enabled = true\\1'),  # [realtime], the first table with the key
        (r'^cpu = -1', 'cpu = 0'),
        (r'^allow_refused = false', 'allow_refused = true'),
    ])
    if kind == "firmware":
        notify_path = os.path.join(work, "notify")
        notify = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
        notify.bind(notify_path)
        env = dict(os.environ, NOTIFY_SOCKET=notify_path, WATCHDOG_USEC="1000000")
        env.pop("WATCHDOG_PID", None)
        p = subprocess.run([strace, "-f", "-qq", "-o", trace, firmware, "--config", cfg, "--duration", "1"],
                           capture_output=True, text=True, env=env, timeout=120)
        notify.setblocking(False)
        messages = []
        try:
            while True:
                messages.append(notify.recv(4096).decode())
        except BlockingIOError:
            pass
        check(p.returncode in (0, 3, 4), f"isc-firmware ran under strace (exit {p.returncode}) {p.stderr.strip()[-400:]}")
        check(any("READY=1" in m for m in messages), "it told the notify socket it is ready")
        calls = traced_calls(trace, {})

        # The cell template on the real drivers, peers silent; this run's own ports and names.
        offset = 20000 + os.getpid() % 20000
        key = os.path.join(work, "haptic.key")
        with open(key, "w") as f:
            f.write(os.urandom(32).hex() + "\n")
        os.chmod(key, 0o600)
        vision = f"/isc_vision_syscalls_{os.getpid()}"
        cell_ring = ring + "-cell"
        cell = config(work, cell_ring, [
            (r'^shm_group = .*$', f'shm_group = "{group}"'),
            (r'^writer_user = .*$', f'writer_user = "{os.getuid()}"'),
            (r'^writer_group = .*$', f'writer_group = "{os.getgid()}"'),
            (r'^shm_name = "/isc_vision"', f'shm_name = "{vision}"'),
            (r'^cpu = -1', 'cpu = 0'),
            (r'^auth_key_file = ""', f'auth_key_file = "{key}"'),  # the haptic link's, the first
        ], source=cell_toml, out="cell.toml")  # (its first shm_name, the ring's, is cell_ring)
        text = open(cell).read()
        text = re.sub(r'^(local_port|peer_port) = (\d+)', lambda m: f"{m.group(1)} = {int(m.group(2)) + offset}", text,
                      flags=re.M)
        open(cell, "w").write(text)
        writer = subprocess.Popen([vision_sim, "--name", vision, "--duration", "30"], stdout=subprocess.DEVNULL,
                                  stderr=subprocess.PIPE, text=True)
        try:
            check(wait_for("/dev/shm" + vision), "isc-vision-sim created the vision segment")
            p = subprocess.run([strace, "-f", "-qq", "-o", trace, firmware, "--config", cell, "--duration", "1"],
                               capture_output=True, text=True, timeout=120)
        finally:
            writer.terminate()
            writer.communicate(timeout=10)
            try:
                os.unlink("/dev/shm" + vision)
            except OSError:
                pass
        # Silent peers: the haptic link is lost, a latched stop (3); anything but a start-up failure.
        check(p.returncode in (0, 3, 4) and "ticks" in p.stdout,
              f"isc-firmware ran on the cell template under strace (exit {p.returncode}) {p.stderr.strip()[-400:]}")
        calls = traced_calls(trace, calls)
    else:
        fw = subprocess.Popen([firmware, "--config", cfg, "--duration", "3"], stdout=subprocess.DEVNULL,
                              stderr=subprocess.PIPE, text=True)
        check(wait_for("/dev/shm" + ring), "the firmware created its ring")
        args = [record, "--name", ring, "--out", os.path.join(work, "telemetry.csv"), "--every", "10",
                "--blackbox", work]
        p = subprocess.run([strace, "-f", "-qq", "-o", trace] + args, capture_output=True, text=True, timeout=120)
        fw.communicate(timeout=30)
        check(p.returncode == 0, f"isc-record ran under strace (exit {p.returncode}) {p.stderr.strip()[-400:]}")
        rows = sum(1 for _ in open(os.path.join(work, "telemetry.csv"))) - 1 if os.path.exists(
            os.path.join(work, "telemetry.csv")) else 0
        check(rows > 10, f"it recorded the ring ({rows} rows)")
        calls = traced_calls(trace, {})

    check(len(calls) > 20, f"{len(calls)} distinct system calls traced")
    if kind == "firmware":
        # The paths the unit must let through were taken: the ring's group, the loop's sleep.
        # AddressSanitizer intercepts mlockall as a no-op (its shadow memory cannot be locked),
        # so a sanitized build never makes the call: the release tree's run asks for it.
        sanitized = os.environ.get("ISC_SANITIZED") == "1"
        for needed in ("fchown", "clock_nanosleep", "mlockall", "sched_setscheduler", "bind", "sendto", "recvfrom"):
            if needed == "mlockall" and sanitized:
                print("  --   mlockall not asked of a sanitized build (ASan makes it a no-op)")
                continue
            check(needed in calls, f"the trace holds {needed}")
    refused = sorted(c for c in calls if (c not in filtered) == allow_list)
    check(not refused, "every call is allowed by the unit's SystemCallFilter" +
          (": refused " + ", ".join(f"{c} ({calls[c]}x)" for c in refused) if refused else
           f" ({', '.join(sorted(calls))})"))
finally:
    try:
        os.unlink("/dev/shm" + ring)
    except OSError:
        pass
    shutil.rmtree(work, ignore_errors=True)

if failures:
    print(f"FAILED: {len(failures)} check(s)")
    sys.exit(1)
print("PASSED")

#!/usr/bin/env python3
"""isc-firmware as a process (docs/safety.md): what signals, stalls, the service manager
and shared memory do to it.

    isc_firmware_process_test.py ISC_FIRMWARE SIM_TOML

- SIGTERM while running: the stop sequence runs to its end, exit 0.
- SIGSTOP for 300 ms: on resumption the stall is a safe stop (loop_stall), exit 4.
- Under systemd's notify protocol (a NOTIFY_SOCKET of our own, WATCHDOG_USEC): READY=1 once
  the loop runs, WATCHDOG=1 pings while it ticks and none while it is stopped, STOPPING=1.
- The telemetry ring truncated under the running firmware: no SIGBUS, telemetry_lost
  reported, clean exit.
- As root, in a private mount namespace with a 16 MiB /dev/shm: a black box that does not
  fit is a start-up error naming telemetry.black_box_s (no SIGBUS while prefaulting).
- As root, dropped to nobody: a ring group it is not in (shm_group = "root") is a start-up
  error naming the group and EPERM, not the black box's size.
Tolerances: this machine is shared and not real-time; no assertion depends on a delay being
met exactly (the stall is 300 ms against a 50 ms bound; pings are counted with margins).
"""
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time

firmware, sim_toml = sys.argv[1], sys.argv[2]
work = tempfile.mkdtemp(prefix="isc-fw-process-")
failures = []


def check(ok, what):
    print(("  ok   " if ok else "  FAIL ") + what)
    if not ok:
        failures.append(what)


def config(name, edits=(), stall_ms=1000):
    """sim.toml with its own ring; the stall bound raised except where a stall is the point,
    so a loaded test machine taking the CPU away for a while cannot fail the other checks."""
    text = open(sim_toml).read()
    text = re.sub(r'^shm_name = .*$', f'shm_name = "{name}"', text, flags=re.M)
    text = re.sub(r'^stall_limit_ms = .*$', f'stall_limit_ms = {stall_ms}', text, flags=re.M)
    text = re.sub(r'^deadline_miss_limit = .*$', 'deadline_miss_limit = 1000', text, flags=re.M)
    for pattern, repl in edits:
        text = re.sub(pattern, repl, text, flags=re.M)
    path = os.path.join(work, name.strip("/") + ".toml")
    open(path, "w").write(text)
    return path


def wait_for(path, seconds=5.0):
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        if os.path.exists(path):
            return True
        time.sleep(0.01)
    return False


def run(args, env=None):
    return subprocess.Popen([firmware] + args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)


try:
    # SIGTERM: clean stop through the sequence.
    name = f"/isc-test-term-{os.getpid()}"
    p = run(["--config", config(name)])
    wait_for("/dev/shm" + name)
    time.sleep(0.8)
    p.send_signal(signal.SIGTERM)
    out, err = p.communicate(timeout=10)
    check(p.returncode == 0, f"SIGTERM: exit {p.returncode} (0: the stop sequence ran to its end) {err.strip()[-300:]}")

    # SIGSTOP for 300 ms: a stall.
    name = f"/isc-test-stall-{os.getpid()}"
    p = run(["--config", config(name, stall_ms=50), "--duration", "3"])
    wait_for("/dev/shm" + name)
    time.sleep(1.0)
    p.send_signal(signal.SIGSTOP)
    time.sleep(0.3)
    p.send_signal(signal.SIGCONT)
    out, err = p.communicate(timeout=15)
    check(p.returncode == 4, f"SIGSTOP 300 ms: exit {p.returncode} (4: could not hold its period)")
    check("stall stop" in err, f"the stall is named: {err.strip()[-200:]}")
    m = re.search(r"(\d+) missed periods", out)
    check(m is not None and int(m.group(1)) >= 250, f"the missed periods are counted ({m.group(1) if m else '?'} >= 250)")

    # The service manager's notify protocol and watchdog.
    name = f"/isc-test-notify-{os.getpid()}"
    sock_path = os.path.join(work, "notify.sock")
    s = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
    s.bind(sock_path)
    s.settimeout(0.05)
    env = dict(os.environ, NOTIFY_SOCKET=sock_path, WATCHDOG_USEC="200000")  # pings every 100 ms
    received = []  # (monotonic time, message), read continuously as a service manager does
    reading = True

    def reader():
        while reading:
            try:
                message = s.recv(4096).decode()
                received.append((time.monotonic(), message))  # stamped on arrival, not when recv began
            except socket.timeout:
                pass

    thread = threading.Thread(target=reader)
    thread.start()
    p = run(["--config", config(name), "--duration", "4"], env=env)
    time.sleep(1.5)
    stopped_at = time.monotonic()
    p.send_signal(signal.SIGSTOP)
    time.sleep(0.7)
    resumed_at = time.monotonic()
    p.send_signal(signal.SIGCONT)
    out, err = p.communicate(timeout=20)
    time.sleep(0.2)
    reading = False
    thread.join()
    s.close()
    before = [m for t, m in received if t < stopped_at]
    # From 0.25 s into the stop: a ping sent just before it may still be read late on a busy host.
    during = [m for t, m in received if stopped_at + 0.25 < t < resumed_at]
    after = [m for t, m in received if t >= resumed_at]
    check(any("READY=1" in m for m in before), "READY=1 once the loop runs")
    pings = sum("WATCHDOG=1" in m for m in before)
    check(pings >= 5, f"WATCHDOG=1 while the loop ticks ({pings} in 1.5 s at a 100 ms pace)")
    check(not any("WATCHDOG=1" in m for m in during), f"no ping while the process is stopped ({during})")
    check(any("STOPPING=1" in m for m in after), "STOPPING=1 at shutdown")

    # The telemetry ring truncated under the running firmware.
    name = f"/isc-test-trunc-{os.getpid()}"
    p = run(["--config", config(name), "--duration", "2"])
    wait_for("/dev/shm" + name)
    time.sleep(0.5)
    os.truncate("/dev/shm" + name, 0)
    out, err = p.communicate(timeout=15)
    check(p.returncode == 0, f"truncated ring: exit {p.returncode}, no SIGBUS ({err.strip()[-200:]})")
    check("telemetry_lost" in out + err or "faults logged" in out, "the firmware ran on")
    m = re.search(r"(\d+) faults logged", out)
    check(m is not None and int(m.group(1)) >= 1, "the loss is in the fault log (telemetry_lost)")

    # A black box larger than /dev/shm: a start-up error naming the key.
    if os.geteuid() == 0 and shutil.which("unshare"):
        cfg = config("/isc-test-big", [(r"^black_box_s = .*$", "black_box_s = 600.0")])
        r = subprocess.run(["unshare", "-m", "sh", "-c",
                            f"mount -t tmpfs -o size=16m tmpfs /dev/shm && exec {firmware} --config {cfg} --duration 1"],
                           capture_output=True, text=True, timeout=60)
        check(r.returncode == 1, f"black_box_s = 600 on a 16 MiB /dev/shm: exit {r.returncode} (1, not a SIGBUS)")
        check("telemetry.black_box_s" in r.stderr and "cannot reserve" in r.stderr,
              f"the error names the key and the space: {r.stderr.strip()[-300:]}")
    else:
        print("  skip the /dev/shm size check (needs root and unshare)")

    # A ring group refused (fchown: not a member; a unit's seccomp filter does the same): a
    # start-up error naming the errno, not a black box too large.
    if os.geteuid() == 0 and shutil.which("setpriv"):
        name = f"/isc-test-group-{os.getpid()}"
        cfg = config(name, [(r"^(shm_mode = .*)$", '\\1\nshm_group = "root"')])
        os.chmod(work, 0o755)
        os.chmod(cfg, 0o644)
        r = subprocess.run(["setpriv", "--reuid=65534", "--regid=65534", "--clear-groups", firmware, "--config", cfg,
                            "--duration", "1"], capture_output=True, text=True, timeout=60)
        check(r.returncode == 1, f"shm_group refused: exit {r.returncode} (1: start-up failed)")
        check("EPERM" in r.stderr and "group 0" in r.stderr and "black_box_s" not in r.stderr,
              f"the error names the group and EPERM, not the black box's size: {r.stderr.strip()[-300:]}")
    else:
        print("  skip the refused-group check (needs root and setpriv)")
finally:
    shutil.rmtree(work, ignore_errors=True)
    for f in os.listdir("/dev/shm"):
        if f.startswith("isc-test-") and str(os.getpid()) in f:
            os.unlink("/dev/shm/" + f)

print(f"isc-firmware process test: {len(failures)} failure(s)")
sys.exit(1 if failures else 0)

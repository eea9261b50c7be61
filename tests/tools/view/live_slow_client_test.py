#!/usr/bin/env python3
"""isc-view live, with a browser that does not read: the issue's "a slow browser drops frames,
never the ring", as behaviour (no timing of the loop; this machine is noisy).

isc-view follows the ring of `isc-firmware --duration S`. One /api/live client connects with a
tiny receive buffer and reads nothing, so the server's writes to it block; a normal client
reads the stream beside it. The stalled client stays connected, unread, until the firmware has
ended. Asserted: the normal client still gets >= 30 frames/s with t
increasing, the stalled client really was stalled (few frames reached it), isc-view's follower
lost no record of the ring (/api/status records_lost 0, and it received every tick the firmware
reports), and the firmware ran its duration and exited 0.
    live_slow_client_test.py ISC_FIRMWARE ISC_VIEW CONFIG
"""
import json
import os
import re
import select
import socket
import subprocess
import sys
import tempfile
import time
import urllib.parse
import urllib.request

firmware, view, config_src = sys.argv[1:4]
DURATION = 8  # s of firmware; the normal client reads 2 s of it while the slow one hangs
ring = f"/isc-test-view-slow-{os.getpid()}"
work = tempfile.mkdtemp()
procs = []


def fail(msg):
    print(f"FAIL: {msg}")
    sys.exit(1)


def cleanup():
    for p in procs:
        if p.poll() is None:
            p.kill()
            p.wait()
    try:
        os.unlink("/dev/shm/" + ring.lstrip("/"))
    except FileNotFoundError:
        pass
    subprocess.run(["rm", "-rf", work], check=False)


def status(url):
    return json.load(urllib.request.urlopen(url + "/api/status", timeout=5))


def wait_state(url, state, seconds=10):
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        s = status(url)
        if s["state"] == state:
            return s
        time.sleep(0.05)
    fail(f"isc-view never reported '{state}' (it says {s['state']}: {s['detail']})")


def open_stream(url, stalled=False):
    """A raw HTTP/1.1 GET of /api/live. A stalled one: a tiny receive buffer and segment size,
    set before connecting, so the server's send buffer for it (sized from the segments: loopback's
    64 KB ones would let it take MBs) fills within a second and its writes block."""
    u = urllib.parse.urlparse(url)
    sock = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    if stalled:
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 2048)
        sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_MAXSEG, 536)
    sock.connect((u.hostname, u.port))
    sock.sendall(f"GET /api/live HTTP/1.1\r\nHost: {u.netloc}\r\nAccept: text/event-stream\r\n\r\n".encode())
    return sock


def frames_in(data):
    """The frame events' bodies in an SSE byte stream (chunked transfer: the chunk-size lines
    sit between messages and are no 'data:' lines, so whole lines are enough)."""
    out = []
    for block in data.decode("utf-8", "replace").split("\n\n"):
        lines = block.split("\n")
        if "event: frame" in block:
            for l in lines:
                if l.startswith("data: "):
                    try:
                        out.append(json.loads(l[6:]))
                    except ValueError:
                        pass  # the last, cut message
    return out


try:
    with open(config_src) as f:
        cfg = f.read()
    # Its own ring; the stall and miss bounds raised, as in isc-record's test: a loaded machine must
    # not turn this into a safety stop (that is not what is tested here).
    cfg = re.sub(r"(?m)^shm_name = .*", f'shm_name = "{ring}"', cfg)
    cfg = re.sub(r"(?m)^stall_limit_ms = .*", "stall_limit_ms = 1000", cfg)
    cfg = re.sub(r"(?m)^deadline_miss_limit = .*", "deadline_miss_limit = 1000", cfg)
    cell = os.path.join(work, "cell.toml")
    with open(cell, "w") as f:
        f.write(cfg)

    view_log = open(os.path.join(work, "view.log"), "w+")
    procs.append(subprocess.Popen([view, "--live", "--ring", ring, "--config", cell, "--port", "0"],
                                  stdout=view_log, stderr=subprocess.STDOUT))
    url = None
    for _ in range(500):
        view_log.seek(0)
        m = re.search(r"http://127\.0\.0\.1:\d+", view_log.read())
        if m:
            url = m.group(0)
            break
        if procs[0].poll() is not None:
            break
        time.sleep(0.02)
    if not url:
        view_log.seek(0)
        fail(f"isc-view printed no address: {view_log.read()}")
    wait_state(url, "waiting")

    fw_log = open(os.path.join(work, "firmware.log"), "w+")
    fw = subprocess.Popen([firmware, "--config", cell, "--duration", str(DURATION)], stdout=fw_log, stderr=subprocess.STDOUT)
    procs.append(fw)
    wait_state(url, "following")

    # The stalled browser: connected, never read. Its window closes after a few KB; the server's
    # thread for it blocks in write (and its write times out), nothing else should notice.
    slow = open_stream(url, stalled=True)
    slow_since = time.monotonic()
    time.sleep(1.5)

    # The normal browser, beside it: 2 s of the stream.
    normal = open_stream(url)
    data, end = b"", time.monotonic() + 2.0
    while (left := end - time.monotonic()) > 0:
        if select.select([normal], [], [], left)[0]:
            chunk = normal.recv(65536)
            if not chunk:
                break
            data += chunk
    normal.close()
    frames = frames_in(data)
    t = [f["frame"]["t"] for f in frames]
    rate = len(frames) / 2.0
    if rate < 30:
        fail(f"beside a stalled client the stream gave {len(frames)} frames in 2 s ({rate:.0f} Hz < 30 Hz)")
    if not all(b > a for a, b in zip(t, t[1:])):
        fail("the normal client's time does not advance")
    if len(frames[-1]["pose"]["gripper_arm"]) != 9:
        fail("the normal client's last frame has no pose")
    print(f"ok   beside a stalled client: {len(frames)} frames in 2 s ({rate:.0f} Hz), t {t[0]:.3f} -> {t[-1]:.3f} s")

    # The firmware runs its duration out, unaware: exit 0; the follower lost nothing of its ring.
    try:
        rc = fw.wait(timeout=DURATION + 30)
        fw_end = time.monotonic()
    except subprocess.TimeoutExpired:
        fail(f"the firmware did not end within {DURATION + 30} s of --duration {DURATION}")
    fw_log.seek(0)
    fw_out = fw_log.read()
    if rc != 0:
        fail(f"the firmware exited {rc}:\n{fw_out}")
    ticks = re.search(r"(\d+) ticks", fw_out)
    if not ticks:
        fail(f"no tick count in the firmware's output:\n{fw_out}")
    ticks = int(ticks.group(1))
    s = wait_state(url, "stopped")
    if s["records_lost"] != 0:
        fail(f"isc-view's follower lost {s['records_lost']} records (received {s['records_received']})")
    # It attached before the firmware started, so it saw every record the firmware wrote.
    if s["records_received"] < ticks - 1 or s["records_received"] > ticks + 1:
        fail(f"the follower received {s['records_received']} records, the firmware ran {ticks} ticks")
    print(f"ok   firmware --duration {DURATION} exited 0 ({ticks} ticks); the follower received "
          f"{s['records_received']} records, lost {s['records_lost']}")

    # The stalled client was stalled, the whole run: what reached it (the kernel's buffers, and
    # whatever the server could still push while it is drained now) is a small part of what the
    # stream sent meanwhile. The server may have given up on it (its write timed out): EOF.
    stalled_for = fw_end - slow_since  # the stream has new rows only while the firmware runs
    slow.setblocking(False)
    got, closed = b"", False
    end = time.monotonic() + 0.3
    while time.monotonic() < end:
        try:
            chunk = slow.recv(65536)
            if not chunk:
                closed = True
                break
            got += chunk
        except BlockingIOError:
            time.sleep(0.01)
    slow.close()
    slow_frames = len(frames_in(got))
    sent = rate * stalled_for
    if slow_frames > 0.5 * sent:
        fail(f"the 'stalled' client got {slow_frames} frames of ~{sent:.0f}: it was not stalled, the test tests nothing")
    print(f"ok   the stalled client got {slow_frames} frames of the ~{sent:.0f} sent in {stalled_for:.1f} s"
          + (" (the server closed its stream)" if closed else ""))

    view_proc = procs[0]
    view_proc.terminate()
    if view_proc.wait(timeout=10) != 0:
        fail("isc-view did not stop with 0 on SIGTERM")
    print("isc-view live with a stalled client: ok")
finally:
    cleanup()

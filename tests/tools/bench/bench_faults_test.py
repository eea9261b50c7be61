"""Faults on the wire through the bench (tools/run-bench, docs/bench.md), each asserting the
firmware's outcome and the safe state seen *at the device end* in cell_events.jsonl:
  sigterm  SIGTERM to isc-firmware while the arm moves: every drive of both arms reaches
           quick_stop_active then switch_on_disabled, the device's force goes to zero;
  kill     kill -9 of isc-firmware: the CiA 402 drives stop by their own heartbeat consumer
           (heartbeat_consumer_timeout, quick stop, switch-on disabled), the joint UDP bridge
           by its command watchdog (quick stop);
  cellstop SIGSTOP of isc-cell for 1 s (every device silent): the firmware's watchdogs stop
           everything (drive_link_lost / haptic_link_lost, exit 3), and the drives are told
           to quick stop when they hear again;
  haptic_link_loss, vision_dropout, vision_future_timestamp (1.5 s at 5 s), datagram_loss
           (20 % for 3 s): the scenario's [[fault]] applied by isc-cell; the firmware's fault
           codes at their configured times (haptic_link_lost after the link timeout, latched;
           vision_bad_timestamp, vision_stale after 100 ms, vision_lost 400 ms later, latched)
           and the drives quick-stopped at the device end; through the loss the run goes on
           and the firmware's exit line counts the missing datagrams of every link;
  vision_killed  the bench's vision process of its own (run-bench --vision relay: isc-cell
           publishes the camera's view, isc-vision-sim --scene the poses) killed at 6 s:
           vision_stale, then vision_lost as configured (as vision_dropout), a latched stop;
  loop_stall SIGSTOP of isc-firmware for 300 ms (run-bench, the scenario's loop_stall), with a
           200 ms stall bound: loop_stall on resumption, exit 4, every drive quick-stopped;
  haptic_delay  the haptic link delayed 50 ms each way (+ 2 ms jitter) on the wire by isc-cell
           from 4 s, 30 % of its datagrams lost each way over 6-9 s
           (tests/tools/bench/fault_haptic_delay.toml), the coupling at the gateway: at the
           device end (device.csv, the gateway's own samples) W_k <= E(0) + Z_k at every period
           (tests/tools/sim/check_run.py's zoh_bound_check, 1e-9 J), the gateway really measured
           a round trip of both delays, the datagrams were lost, the device applied forces, and
           the firmware ran to its end (exit 0) without a haptic_delay fault;
  estop, drive_fault, heartbeat_loss: the scenario's [[fault]] applied by isc-cell at 5 s
           (tests/tools/bench/fault_<kind>.toml): the firmware's fault code (estop,
           drive_fault, drive_link_lost), a latched stop (exit 3), and at the device end
           every drive quick-stopped (estop: then switch-on disabled, category 1).
Tolerated on this loaded, non-real-time host: the time-supervision overrides of the bench
test (stall 500 ms, 1000 deadline misses, every link/heartbeat/watchdog timeout 400 ms);
bounds with margins: the stop sequence's own bound is quick_stop_timeout_ms +
disable_timeout_ms + 100 ticks = 300 ms, asserted within 1.5 s of the signal; the drives'
watchdog is 400 ms + 50 ms of quick stop, asserted within 2.5 s; the signal's time is taken
from run-bench's output (isc-cell's clock), not assumed.
  bench_faults_test.py SOURCE_DIR BUILD_DIR CASE (sigterm, kill, cellstop or a fault_CASE.toml here)
"""
import json
import os
import re
import subprocess
import sys
import tempfile
import tomllib

from bench_report import fail  # beside this script

src, build, case = sys.argv[1], sys.argv[2], sys.argv[3]
sys.path.insert(0, os.path.join(src, "tests", "tools", "sim"))
AT = 6.0
measured = []  # detection times, printed with the verdict


def firmware_detections(out, events, codes):
    """The firmware's fault log times of CODES, moved to isc-cell's clock: the firmware's clock
    starts later, by the haptic link's first up (its first datagram), a few ms late at most."""
    log = open(os.path.join(out, "firmware.log")).read()
    offset = min(e["t"] for e in events if e["device"] == "haptic" and e["event"] == "link_up")
    return sorted(float(t) + offset for code in codes for t in re.findall(r"\b" + code + r" at ([0-9.]+) s", log))


def moving_before(out, t0, span=0.5):
    """The largest change of a gripper-arm joint (rad, cell.csv's truth) over the SPAN before t0."""
    import csv
    rows = [r for r in csv.DictReader(open(os.path.join(out, "cell.csv"))) if t0 - span <= float(r["t"]) <= t0]
    if len(rows) < 2:
        return 0.0
    return max(abs(float(rows[-1][f"gripper_q{j}"]) - float(rows[0][f"gripper_q{j}"])) for j in range(1, 7))


def first(events, device, names, after, within):
    for e in events:
        if e["device"] == device and e["event"] in names and after <= e["t"] <= after + within:
            return e["t"]
    return None


with tempfile.TemporaryDirectory() as out:
    env = dict(os.environ, ISC_BUILD_DIR=build)
    offset = 10000 + (os.getpid() % 400) * 50
    device_end = case in ("estop", "drive_fault", "heartbeat_loss", "haptic_delay")
    # The faults of the scenario whose outcome is the firmware's own reaction (tests/tools/bench/fault_<case>.toml).
    scripted = case in ("haptic_link_loss", "vision_dropout", "vision_future_timestamp", "datagram_loss", "loop_stall",
                        "vision_killed")
    extra = {"sigterm": ["--signal-firmware", f"TERM:{AT}"], "kill": ["--signal-firmware", f"KILL:{AT}"],
             "cellstop": ["--stop-cell", f"{AT}:1.0"],
             "vision_killed": ["--vision", "relay", "--kill-vision", str(AT)]}.get(case, [])
    own_scenario = (device_end or scripted) and case != "vision_killed"
    scenario = f"fault_{case}.toml" if own_scenario else "short_bench.toml"
    # A 300 ms stop of the firmware must trip the stall bound: 200 ms here, still above this
    # host's CPU-quota pauses (100-150 ms).
    stall_limit = "200" if case == "loop_stall" else "500"
    r = subprocess.run([os.path.join(src, "tools", "run-bench"), "--scenario",
                        os.path.join(src, "tests", "tools", "bench", scenario), "--out", out,
                        "--stall-limit-ms", stall_limit, "--deadline-miss-limit", "1000", "--timeouts-ms", "400",
                        "--port-offset", str(offset)] + extra, env=env, capture_output=True, text=True, timeout=120)
    print(r.stdout, r.stderr)
    events = [json.loads(line) for line in open(os.path.join(out, "cell_events.jsonl"))]
    if case in ("loop_stall", "vision_killed"):
        m = re.search(r"run-bench: (stall|kill_vision) \S+ at ([0-9.]+) s", r.stdout)
        if not m:
            fail("run-bench did not apply the fault", out)
        t0 = float(m.group(2))
    elif device_end or scripted:
        injected = [e["t"] for e in events if e["device"] == f"fault.{case}" and e["event"] == "injected"]
        if not injected:
            fail(f"isc-cell did not inject {case}", out)
        t0 = injected[0]
    else:
        m = re.search(r"run-bench: (signal|stop_cell) \S+ at ([0-9.]+) s", r.stdout)
        if not m:
            fail("run-bench did not apply the fault", out)
        t0 = float(m.group(2))
    summary = json.load(open(os.path.join(out, "summary.json")))
    exits = summary["bench"]["exit_codes"]
    arms = [(a, j) for a in ("gripper_arm", "camera_arm") for j in range(1, 7)]
    for a, j in arms:
        if first(events, f"{a}.joint{j}", ("operation_enabled",), 0.0, t0) is None:
            fail(f"{a}.joint{j} was not in operation before the fault", out)
    if case == "haptic_delay":
        from check_run import read_device, zoh_bound_check  # the checker isc-sim's runs use
        if r.returncode != 0 or exits["isc-firmware"] != 0:
            fail(f"run-bench {r.returncode}, exit codes {exits}", out)
        if summary.get("haptic_coupling") != "device":
            fail(f"the gateway did not render the coupling ({summary.get('haptic_coupling')})", out)
        kinds = {f["kind"] for f in summary["faults"]}
        if "haptic_delay" in kinds:
            fail(f"the firmware faulted haptic_delay with 100 ms of round trip (bound 250 ms): {summary['faults']}", out)
        cell = summary["bench"]["cell"]
        rtt = cell.get("haptic_max_round_trip_ms")
        # Both delays (100 ms) + jitter (<= 4 ms) + the firmware's hold and the cell's wake-ups.
        if rtt is None or not 100.0 <= rtt <= 1000.0:
            fail(f"the gateway's measured round trip {rtt} ms is not the wire's 2 x 50 ms", out)
        lost_down, lost_up = cell["haptic_commands_lost_on_wire"], cell["haptic_states_lost_on_wire"]
        # 30 % of ~3000 datagrams each way over 6-9 s (fewer up if the cell woke late).
        if not (600 <= lost_down <= 1200 and 400 <= lost_up <= 1200):
            fail(f"datagrams lost on the wire {lost_down} down / {lost_up} up, asked 30 % over 3 s", out)
        if cell["haptic_commands_refused"] != 0:
            fail(f"the gateway refused {cell['haptic_commands_refused']} commands", out)
        system = tomllib.load(open(os.path.join(out, "cell.toml"), "rb"))
        K = system["haptics"]["stiffness"]
        B = system["haptics"]["damping"]
        E0 = system["pspm"]["initial_energy_j"]
        dev = read_device(out)
        y = [dev[f"y_{i + 1}"] for i in range(4)]
        tau = [dev[f"tau_{i + 1}"] for i in range(4)]
        worst, wk, W, Z = zoh_bound_check(y, tau, K, B, system.get("period_s", 1e-3), E0)
        applied = sum(1 for k in range(len(tau[0])) if any(tau[i][k] != 0.0 for i in range(4)))
        print(f"device end: {len(y[0])} periods, {applied} with a force; W at the end {W:.4f} J, "
              f"max W_k {max(dev['W']):.4f} J, E(0) = {E0} J, Z = {Z:.3g} J; "
              f"max (W_k - E(0) - Z_k) = {worst:.4f} J at {dev['t'][wk]:.3f} s; min reservoir {min(dev['tank']):.4f} J; "
              f"round trip {rtt:.1f} ms; lost {lost_down} down / {lost_up} up")
        if applied < 2000:
            fail(f"the device applied a force in {applied} periods only: the bound says little", out)
        if abs(W - dev["W"][-2]) > 1e-9 + 1e-9 * abs(W):
            fail(f"W from the rows {W} J is not the cell's own {dev['W'][-2]} J", out)
        if worst > 1e-9:
            fail(f"W_k exceeds E(0) + Z_k by {worst:.4g} J at {dev['t'][wk]:.3f} s", out)
        if min(dev["tank"]) < 0.0:
            fail(f"the device's reservoir went negative ({min(dev['tank'])} J)", out)
    elif case == "sigterm":
        if r.returncode != 0 or exits["isc-firmware"] != 0:
            fail(f"run-bench {r.returncode}, exit codes {exits}", out)
        # The stop must catch the arm moving (the scenario goes along the trajectory from 1 s).
        moved = moving_before(out, t0)
        if moved < 1e-4:
            fail(f"the gripper arm was not moving when SIGTERM came (max joint change {moved:.2e} rad in 0.5 s)", out)
        measured.append(f"arm moving ({moved * 1e3:.1f} mrad in the 0.5 s before)")
        for a, j in arms:
            qs = first(events, f"{a}.joint{j}", ("quick_stop_active",), t0, 1.5)
            off = first(events, f"{a}.joint{j}", ("switch_on_disabled",), qs if qs is not None else t0, 1.5)
            if qs is None or off is None:
                fail(f"{a}.joint{j}: quick stop {qs}, disabled {off} after SIGTERM at {t0:.3f}", out)
        if first(events, "haptic", ("force_zero",), t0 - 0.01, 1.5) is None:
            fail("the device's force did not go to zero", out)
    elif case == "kill":
        if exits["isc-firmware"] != -9 or r.returncode != 0:
            fail(f"run-bench {r.returncode}, exit codes {exits}", out)
        for j in range(1, 7):
            d = f"gripper_arm.joint{j}"
            hb = first(events, d, ("heartbeat_consumer_timeout",), t0, 2.5)
            qs = first(events, d, ("quick_stop_active",), t0, 2.5)
            off = first(events, d, ("switch_on_disabled",), qs if qs is not None else t0, 2.5)
            if hb is None or qs is None or off is None:
                fail(f"{d}: consumer timeout {hb}, quick stop {qs}, disabled {off} after kill -9 at {t0:.3f}", out)
            # The consumer time the firmware configured (400 ms here, --timeouts-ms) is the one
            # that acted: not before it (0.1 s for the heartbeat period and the clocks).
            if hb < t0 + 0.3:
                fail(f"{d}: consumer timeout {hb - t0:.3f} s after kill -9, before the configured 0.4 s", out)
        measured.append(f"gripper_arm heartbeat consumer timeout +{hb - t0:.3f} s")
        for j in range(1, 7):
            if first(events, f"camera_arm.joint{j}", ("quick_stop_active",), t0, 2.5) is None:
                fail(f"camera_arm.joint{j}: the bridge's watchdog did not quick-stop it", out)
    elif device_end:  # estop, drive_fault, heartbeat_loss
        code = {"estop": "estop", "drive_fault": "drive_fault", "heartbeat_loss": "drive_link_lost"}[case]
        log = open(os.path.join(out, "firmware.log")).read()
        seen = [float(t) for t in re.findall(code + r" at ([0-9.]+) s", log)]
        if exits["isc-firmware"] != 3 or not seen:
            fail(f"the firmware did not stop on {code}: exit codes {exits}", out)
        # The firmware's t starts after isc-cell's; its detection is within the documented time
        # (estop, drive fault: the tick the datagram/frame is read; heartbeat: 400 ms + 1 tick):
        # asserted within 1.5 s of the injection on the cell's clock, with the start offset.
        offset = min(e["t"] for e in events if e["device"] == "haptic" and e["event"] == "link_up")
        if not t0 - 0.5 <= seen[0] + offset <= t0 + 1.5:
            fail(f"{code} detected at {seen[0]:.3f} s (firmware) + {offset:.3f}, injected at {t0:.3f}", out)
        for a, j in arms:
            if case == "drive_fault" and (a, j) == ("gripper_arm", 1):
                if first(events, "gripper_arm.joint1", ("fault",), t0 - 0.01, 0.5) is None:
                    fail("gripper_arm.joint1 not in fault at the device end", out)
                continue
            qs = first(events, f"{a}.joint{j}", ("quick_stop_active",), t0 - 0.01, 2.5)
            if qs is None:
                fail(f"{a}.joint{j} not quick-stopped after {case} at {t0:.3f}", out)
            if case == "estop" and first(events, f"{a}.joint{j}", ("switch_on_disabled",), qs, 1.5) is None:
                fail(f"{a}.joint{j} not disabled after the e-stop's quick stop (category 1)", out)
        if case == "estop" and first(events, "haptic", ("estop_pressed",), t0 - 0.01, 0.1) is None:
            fail("the e-stop button was not seen pressed at the device end", out)
    elif scripted:
        log = open(os.path.join(out, "firmware.log")).read()

        def detected(code):
            return [float(t) for t in re.findall(r"\b" + code + r" at ([0-9.]+) s", log)]

        # The firmware's clock starts after isc-cell's: its times move to the cell's by the
        # haptic link's first up (the firmware's first datagram), a few ms late at most.
        offset = min(e["t"] for e in events if e["device"] == "haptic" and e["event"] == "link_up")

        def within(code, low, high):
            # Detections before the fault cannot be its own: this loaded host can pause a
            # process past a bound (a transient vision_stale at 1.5 s was seen); they are
            # reported, and the first one from the fault on must fall in [low, high].
            before = [t + offset for t in detected(code) if t + offset < t0 - 0.05]
            if before:
                measured.append(f"{len(before)} {code} before the fault (first at {before[0]:.3f} s)")
            seen = [t for t in detected(code) if t + offset >= t0 - 0.05]
            if not seen:
                fail(f"no {code} in the firmware's fault log from the fault on (exit codes {exits})", out)
            t = seen[0] + offset
            if not low <= t <= high:
                fail(f"{code} at {t:.3f} s (cell clock), outside [{low:.3f}, {high:.3f}]; fault at {t0:.3f}", out)
            measured.append(f"{code} +{t - t0:.3f} s")
            return t

        def stopped_at_device(after):
            for a, j in arms:
                if first(events, f"{a}.joint{j}", ("quick_stop_active",), after, 2.5) is None:
                    fail(f"{a}.joint{j} not quick-stopped at the device end after {after:.3f} s", out)

        if case == "datagram_loss":
            # 20 % of what the cell sends, for 3 s: the links' 400 ms timeouts ride through it.
            if exits["isc-firmware"] != 0 or r.returncode != 0:
                fail(f"the run did not end normally through 20 % loss: exit codes {exits}", out)
            m = re.search(r"links: haptic received (\d+) accepted \d+ missing (\d+)", log)
            cam = re.search(r"camera_arm received \d+ accepted \d+ missing (\d+)", log)
            can = re.search(r"gripper_arm datagrams received \d+ accepted \d+ missing (\d+)", log)
            if not (m and cam and can):
                fail("the firmware's exit line has no link counters", out)
            # The cell sends one haptic and one joint state per wake-up (about 3000 in 3 s, fewer
            # when a late cell catches up), and about 6.6 CAN frames per period (TPDOs and
            # heartbeats of 6 nodes): 20 % of that, asserted within a factor of about 4.
            for name, missing, low, high in (("haptic", m.group(2), 150, 1200), ("camera_arm", cam.group(1), 150, 1200),
                                             ("gripper_arm CAN", can.group(1), 1000, 8000)):
                if not low <= int(missing) <= high:
                    fail(f"{name}: {missing} datagrams counted missing, expected in [{low}, {high}]", out)
            for a, j in arms:
                if first(events, f"{a}.joint{j}", ("quick_stop_active", "fault"), t0, 3.5) is not None:
                    fail(f"{a}.joint{j} stopped during the loss", out)
        elif case == "haptic_link_loss":
            # 400 ms link timeout, then the loss latches after haptic_loss_stop_ms (100).
            if exits["isc-firmware"] != 3:
                fail(f"the firmware did not end in a latched safety stop: exit codes {exits}", out)
            lost = within("haptic_link_lost", t0 + 0.2, t0 + 1.4)
            stopped_at_device(lost - 0.05)
        elif case == "loop_stall":
            if exits["isc-firmware"] != 4:
                fail(f"the firmware did not exit 4 (period lost) after a 300 ms stop: exit codes {exits}", out)
            stall = within("loop_stall", t0 + 0.15, t0 + 1.3)
            stopped_at_device(t0)
        else:
            # vision_freeze_ms 100 then vision_stop_ms 500: stale, then lost (a latched stop).
            if exits["isc-firmware"] != 3:
                fail(f"the firmware did not end in a latched safety stop: exit codes {exits}", out)
            if case == "vision_future_timestamp":
                within("vision_bad_timestamp", t0 - 0.05, t0 + 1.0)
            if case == "vision_killed" and exits.get("vision") != -9:
                fail(f"the vision process was not the one killed: exit codes {exits}", out)
            # The last pose may have been captured a frame and the latency before the fault
            # (the cell's [sim] camera), and the two clocks differ by a few ms.
            cell_config = tomllib.load(open(os.path.join(out, "cell.toml"), "rb"))
            camera = cell_config["sim"]
            freeze = cell_config["safety"]["vision_freeze_ms"] * 1e-3
            earliest = freeze - 1.0 / camera["vision_rate_hz"] - camera["vision_latency_s"] - 0.01
            stale = within("vision_stale", t0 + earliest, t0 + 1.0)
            lost = within("vision_lost", stale + 0.2, t0 + 2.0)
            if not 0.2 <= lost - stale <= 0.8:
                fail(f"vision lost {lost - stale:.3f} s after stale (configured 0.4)", out)
            stopped_at_device(lost - 0.05)
    else:
        if exits["isc-firmware"] != 3:
            fail(f"the firmware did not end in a latched safety stop: exit codes {exits}", out)
        kinds = {f["kind"] for f in summary["faults"]}
        if not kinds & {"drive_link_lost", "haptic_link_lost"}:
            fail(f"no link loss among the faults {summary['faults']}", out)
        # Detected by the links' timeouts (400 ms here, --timeouts-ms) into the cell's 1 s
        # silence: not before them, and within them plus this host's pauses.
        lost = [t for t in firmware_detections(out, events, ("drive_link_lost", "haptic_link_lost")) if t >= t0 - 0.05]
        if not lost or not t0 + 0.3 <= lost[0] <= t0 + 1.4:
            fail(f"the first link loss at {lost[:1]} s (cell clock), not in [{t0 + 0.3:.3f}, {t0 + 1.4:.3f}]", out)
        measured.append(f"link loss +{lost[0] - t0:.3f} s")
        for a, j in arms:
            if first(events, f"{a}.joint{j}", ("quick_stop_active", "switch_on_disabled"), t0, 5.0) is None:
                seen = [e for e in events if e["device"] in (f"{a}.joint{j}", a, "cell")]
                fail(f"{a}.joint{j} was not stopped after the cell resumed; its events: {seen}", out)
    print(f"bench fault {case}: ok (fault at {t0:.3f} s, {', '.join(measured) + ', ' if measured else ''}exit codes {exits})")

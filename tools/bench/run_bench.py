"""tools/run-bench (this file does its work): the firmware on its real drivers against the cell simulated in other
processes (docs/bench.md).

  tools/run-bench --scenario FILE --out DIR [--duration S] [--can udp|socketcan]
                  [--stall-limit-ms MS] [--deadline-miss-limit N] [--timeouts-ms MS] [--port-offset N]
                  [--every N] [--candump] [--signal-firmware TERM:T|KILL:T] [--stop-cell T:S]
                  [--vision cell|relay|visp] [--tracker-config FILE] [--vision-freeze-ms MS] [--kill-vision T]

Starts isc-cell (every device on the wire), isc-firmware --config DIR/cell.toml (hal =
"hardware": real sockets, its real-time runner) and isc-record, runs the scenario in real
time, stops everything cleanly (isc-firmware by --duration, then SIGTERM to isc-cell; every
exit code checked) and writes, besides the cell's files (cell_events.jsonl, cell.csv,
cell_summary.json) and each program's log:
  DIR/telemetry.csv  isc-record's, every N-th tick (default 10, as isc-sim): isc-sim's columns
  DIR/summary.json   isc-sim's keys, from the recorded ring and the cell's truth, plus "bench"
DIR/cell.toml is config/bench/cell.toml — or, when the scenario names a system config, that config with
the bench's hal, [realtime] and [hardware.*] tables grafted on (the scenario's control law, costs, cue,
PSPM, safety and [sim] as they are) — with only what a bench run must change: the vision
writer and telemetry group are the running user's, the shared-memory names and (with
--port-offset) the ports are this run's own, --can socketcan puts the gripper arm's CAN on
vcan0, and --stall-limit-ms / --deadline-miss-limit / --timeouts-ms (every link, heartbeat and
drive-watchdog timeout, and the joint-UDP link's round-trip bound) raise the time supervision's bounds for a loaded, non-real-time host. summary.json lists each change ("bench.config_changes").
A [[fault]] kind = "loop_stall" is applied by stopping isc-firmware (SIGSTOP, then SIGCONT).
--candump records the gripper arm's bus in candump's format to DIR/can0.log (the firmware's
candump_file). --signal-firmware TERM:T / KILL:T signals isc-firmware at T s, --stop-cell T:S stops isc-cell (all
devices silent) for S s: the fault tests (tests/tools/bench/bench_faults_test.py).
--vision: who publishes the poses the firmware reads. cell (default): isc-cell itself; relay:
isc-cell publishes only the camera's view (a scene truth segment) and a process of its own,
isc-vision-sim --scene, publishes it exactly; visp: that process is isc-visp-tracker --source
sim: (config/vision/tracker.toml, or --tracker-config FILE: it renders the view and tracks the
AprilTags; built with ViSP). --vision-freeze-ms raises the firmware's vision_freeze_ms for a
tracker that shares this host's cores (docs/bench.md). --kill-vision T kills that process
(SIGKILL) at T s.
Environment: ISC_BUILD_DIR (default build/release) holds the programs.
Exit codes: 0 every program ran and exited 0 (a firmware killed by --signal-firmware KILL: -9)
and every file was written; 1 a program failed
or did not stop in time (its log is named); 2 bad arguments.
"""
import argparse
import csv
import hashlib
import json
import os
import re
import signal
import subprocess
import sys
import time
from datetime import datetime, timezone

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
FAULT_NAMES = ["none", "vision_stale", "vision_lost", "haptic_link_lost", "deadman_released", "drive_fault",
               "drive_link_lost", "non_finite_input", "output_rejected", "deadline_misses", "estop", "loop_stall",
               "vision_bad_timestamp", "haptic_delay", "write_failed", "vision_untrusted", "telemetry_lost",
               "drive_delay"]


class Failure(Exception):
    pass


def set_keys(text, table, values, drop=()):
    """Sets `key = value` lines inside [table] (TOML text as written: one key per line)."""
    out, current, seen = [], None, set()
    for line in text.splitlines():
        m = re.match(r"^\s*\[([^\[\]]+)\]", line)
        if m:
            if current == table:
                out.extend(f"{k} = {v}" for k, v in values.items() if k not in seen)
            current = m.group(1).strip()
        elif current == table:
            k = re.match(r"^\s*([A-Za-z0-9_]+)\s*=", line)
            if k and k.group(1) in drop:
                continue
            if k and k.group(1) in values:
                out.append(f"{k.group(1)} = {values[k.group(1)]}")
                seen.add(k.group(1))
                continue
        out.append(line)
    if current == table:
        out.extend(f"{k} = {v}" for k, v in values.items() if k not in seen)
    return "\n".join(out) + "\n"


def tables(text):
    """The TOML text split at its table headers: [(name or None for the top, lines)]."""
    blocks, name, lines = [], None, []
    for line in text.splitlines():
        m = re.match(r"^\s*\[\[?([^\[\]]+)\]\]?", line)
        if m:
            blocks.append((name, lines))
            name, lines = m.group(1).strip(), []
        lines.append(line)
    blocks.append((name, lines))
    return blocks


def grafted(system_text, cell_text):
    """The scenario's system config on the bench's devices: its control law, costs, cue, PSPM,
    safety and [sim] as they are, with the bench's hal, [realtime] and [hardware.*] tables."""
    cell = dict((n, l) for n, l in tables(cell_text) if n is not None and not n.startswith("hardware"))
    out = []
    for name, lines in tables(system_text):
        if name is None:
            lines = [re.sub(r'^hal\s*=.*', 'hal = "hardware"', l) for l in lines]
        elif name == "realtime":
            lines = cell["realtime"]
        elif name.startswith("hardware"):
            continue
        out.extend(lines)
    out.extend(l for name, lines in tables(cell_text) if name and name.startswith("hardware") for l in lines)
    return "\n".join(out) + "\n"


def bench_config(args, tag, scenario_text):
    text = open(os.path.join(ROOT, "config", "bench", "cell.toml")).read()
    changes = {}
    # A scenario that names its system config runs with it (the experiments' gains), on the
    # bench's devices; without one, config/bench/cell.toml as it is.
    m = re.search(r'^system\s*=\s*"([^"]*)"', scenario_text, re.M)
    if m:
        path = m.group(1) if m.group(1).startswith("/") else os.path.join(os.path.dirname(os.path.abspath(args.scenario)), m.group(1))
        text = grafted(open(path).read(), text)
        changes["system"] = os.path.relpath(path, ROOT) if path.startswith(ROOT) else path

    def change(table, values, drop=()):
        nonlocal text
        text = set_keys(text, table, values, drop)
        for k, v in values.items():
            changes[f"{table}.{k}"] = v
        for k in drop:
            changes[f"{table}.{k}"] = None

    uid, gid = os.getuid(), os.getgid()
    change("hardware.vision", {"writer_user": f'"{uid}"', "writer_group": f'"{gid}"',
                               "shm_name": f'"/isc_vision_bench_{tag}"'})
    change("telemetry", {"shm_name": f'"/isc-telemetry-bench-{tag}"', "shm_group": f'"{gid}"'})
    if args.stall_limit_ms is not None:
        change("safety", {"stall_limit_ms": repr(args.stall_limit_ms)})
    if args.deadline_miss_limit is not None:
        change("safety", {"deadline_miss_limit": str(args.deadline_miss_limit)})
    if args.vision_freeze_ms is not None:
        change("safety", {"vision_freeze_ms": repr(args.vision_freeze_ms)})
    if args.timeouts_ms is not None:
        t = repr(args.timeouts_ms)
        change("hardware.haptic", {"link_timeout_ms": t})
        change("hardware.camera_arm.udp", {"link_timeout_ms": t})
        change("hardware.gripper_arm", {"heartbeat_timeout_ms": t, "consumer_heartbeat_ms": t})
        # The joint-UDP link's round trip takes the same CPU-quota pauses as its timeout (the
        # key's range ends at 1000 ms).
        change("safety", {"max_drive_round_trip_ms": repr(min(args.timeouts_ms, 1000.0))})
    if args.port_offset:
        for table in ("hardware.haptic", "hardware.gripper_arm.can", "hardware.camera_arm.udp"):
            ports = {}
            in_table = None
            for line in text.splitlines():
                m = re.match(r"^\s*\[([^\[\]]+)\]", line)
                if m:
                    in_table = m.group(1).strip()
                elif in_table == table:
                    p = re.match(r"^\s*(local_port|peer_port)\s*=\s*(\d+)", line)
                    if p:
                        ports[p.group(1)] = str(int(p.group(2)) + args.port_offset)
            if ports:
                change(table, ports)
    if args.candump:
        change("hardware.gripper_arm", {"candump_file": json.dumps(os.path.abspath(os.path.join(args.out, "can0.log")))})
    if args.can == "socketcan":
        change("hardware.gripper_arm", {"interface": '"vcan0"'})
        change("hardware.gripper_arm.can", {"transport": '"socketcan"'},
               drop=("local_address", "local_port", "peer_address", "peer_port", "resync_ms"))
    return text, changes


def wait_for(predicate, seconds, what, log=None):
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        if predicate():
            return
        time.sleep(0.02)
    raise Failure(f"{what} within {seconds} s" + (f" (see {log})" if log else ""))


def stop(proc, name, log, timeout=10.0):
    """SIGTERM, then wait; the exit code is returned (a process that does not end is killed: a failure)."""
    if proc.poll() is None:
        proc.send_signal(signal.SIGTERM)
    try:
        return proc.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()
        raise Failure(f"{name} did not stop within {timeout} s of SIGTERM (see {log})")


def read_telemetry(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return rows


def number(row, key):
    try:
        return float(row[key])
    except (KeyError, ValueError, TypeError):
        return None


def summarise(args, out, rows, cell_summary, firmware_log, config_text, scenario_text, version_line, changes,
              exits, started_utc, actions):
    s = {}
    m = re.search(r"(\d+) ticks, (\d+) deadline misses, (\d+) missed periods", firmware_log)
    s["ticks"] = int(m.group(1)) if m else None
    last = rows[-1] if rows else {}
    s["u_final"] = number(last, "u")
    s["final_distance_error_m"] = cell_summary.get("final_distance_error_m")
    s["final_pointing_error_rad"] = cell_summary.get("final_pointing_error_rad")
    for k in ("final_error_to_original_goal_m", "final_error_to_original_goal_rad", "goal_drift_m", "goal_drift_rad"):
        s[k] = None  # the goal first planned is the controller's state, inside isc-firmware: not on any wire
    hs = [number(r, "H") for r in rows if number(r, "H") is not None]
    hts = [number(r, "H_traj") for r in rows if number(r, "H_traj") is not None]
    tanks = [number(r, "tank") for r in rows if number(r, "tank") is not None]
    s["max_H"] = max(hs) if hs else None
    s["max_H_traj"] = max(hts) if hts else None
    s["min_joint_margin_rad"] = None  # isc-sim evaluates it on its own model; the bench has no such probe
    s["initial_tank_J"] = tanks[0] if tanks else None
    s["min_tank_J"] = min(tanks) if tanks else None
    s["energy_to_operator_J"] = cell_summary.get("energy_to_operator_J")
    s["energy_dissipated_J"] = cell_summary.get("energy_dissipated_J")
    s["haptic_coupling"] = cell_summary.get("haptic_coupling")
    s["device_min_tank_J"] = None  # the gateway's reservoir is not reported by its stand-in (device.csv has the work)
    s["max_haptic_round_trip_ms"] = cell_summary.get("haptic_max_round_trip_ms")  # at the device end
    s["haptic_commands_dropped"] = cell_summary.get("haptic_commands_lost_on_wire")
    s["haptic_states_dropped"] = cell_summary.get("haptic_states_lost_on_wire")
    s["vision_source"] = {"cell": "ideal", "relay": "ideal", "visp": "visp"}[args.vision]
    s["deadline_misses"] = int(m.group(2)) if m else None
    s["missed_periods"] = int(m.group(3)) if m else None
    s["compute_over_period_ticks"] = None  # isc-sim's lock-step count; in real time a late tick is a deadline miss
    c = re.search(r"compute mean [0-9.]+ us max ([0-9.]+) us", firmware_log)
    s["max_tick_compute_us"] = float(c.group(1)) if c else None
    faults, previous = [], 0
    for r in rows:  # each condition once when it appears (at the recorded rows' resolution)
        code = int(number(r, "fault") or 0)
        if code != previous and code != 0:
            faults.append({"t": number(r, "t"), "kind": FAULT_NAMES[code] if code < len(FAULT_NAMES) else str(code)})
        previous = code
    s["faults"] = faults
    s["faults_dropped"] = 0
    s["object_position_m"] = cell_summary.get("object_position_m")
    s["approach_distance_m"] = cell_summary.get("approach_distance_m")
    for k in ("max_planned_H_JL", "max_planned_H_S", "min_planned_joint_margin_rad"):
        s[k] = None  # isc-sim's plan probe (plan_costs.csv) runs off the loop in isc-sim only
    v = re.search(r"isc (\S+), commit (\S+?)[,)]", version_line)
    s["isc_version"] = v.group(1) if v else "unknown"
    s["git_commit"] = v.group(2) if v else "unknown"
    level = re.search(r", for ([a-z0-9-]+)\)", version_line)
    s["cpu_level"] = level.group(1) if level else None
    s["scenario_sha256"] = hashlib.sha256(scenario_text.encode()).hexdigest()
    s["system_config_sha256"] = hashlib.sha256(config_text.encode()).hexdigest()
    s["started_utc"] = started_utc
    s["bench"] = {"can": args.can, "config_changes": changes, "exit_codes": exits, "actions": actions,
                  "cell": {k: cell_summary.get(k) for k in ("simulated_s", "periods_simulated", "periods_dropped",
                                                             "haptic_commands_lost_on_wire",
                                                             "haptic_states_lost_on_wire", "haptic_commands_refused",
                                                             "haptic_max_round_trip_ms")},
                  "telemetry_every": args.every}
    with open(os.path.join(out, "summary.json"), "w") as f:
        json.dump(s, f, indent=2, allow_nan=False, default=lambda x: None)
        f.write("\n")


def main():
    p = argparse.ArgumentParser(prog="run-bench", description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    p.add_argument("--scenario", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--duration", type=float, help="seconds (default: the scenario's duration_s)")
    p.add_argument("--can", choices=("udp", "socketcan"), default="udp")
    p.add_argument("--stall-limit-ms", type=float)
    p.add_argument("--deadline-miss-limit", type=int)
    p.add_argument("--timeouts-ms", type=float, help="every link, heartbeat and drive-watchdog timeout (a loaded host)")
    p.add_argument("--vision-freeze-ms", type=float, help="the vision's freeze bound (safety.vision_freeze_ms): a "
                   "tracker sharing this host's cores delivers its poses later than the cell's camera would")
    p.add_argument("--port-offset", type=int, default=0)
    p.add_argument("--every", type=int, default=10)
    p.add_argument("--candump", action="store_true", help="record the gripper arm's bus to DIR/can0.log (candump format)")
    p.add_argument("--signal-firmware", metavar="SIG:T", help="send SIGTERM or SIGKILL (TERM, KILL) to isc-firmware "
                   "at T s (isc-cell's clock); KILL's exit code is then expected")
    p.add_argument("--stop-cell", metavar="T:S", help="stop isc-cell (SIGSTOP) at T s for S s: every device falls silent")
    p.add_argument("--vision", choices=("cell", "relay", "visp"), default="cell",
                   help="the vision writer: isc-cell (default), a relay process (isc-vision-sim --scene) or the ViSP "
                   "tracker (isc-visp-tracker --source sim:)")
    p.add_argument("--tracker-config", metavar="FILE", default=os.path.join(ROOT, "config", "vision", "tracker.toml"),
                   help="--vision visp: isc-visp-tracker's --config (default config/vision/tracker.toml; "
                   "config/vision/tracker_bench.toml trades accuracy for speed on a host it shares)")
    p.add_argument("--kill-vision", metavar="T", type=float, help="kill the vision process (SIGKILL) at T s "
                   "(--vision relay or visp)")
    args = p.parse_args()
    if args.duration is not None and not args.duration > 0:
        p.error("--duration must be > 0")
    if not os.path.isfile(args.scenario):
        p.error(f"--scenario {args.scenario}: no such file")
    if args.timeouts_ms is not None and not 10.0 <= args.timeouts_ms <= 10000.0:
        p.error("--timeouts-ms must be in 10..10000")
    actions = []  # (t, what, argument)
    try:
        if args.signal_firmware:
            sig, at = args.signal_firmware.split(":")
            if sig not in ("TERM", "KILL"):
                raise ValueError
            actions.append((float(at), "signal", sig))
        if args.stop_cell:
            at, length = args.stop_cell.split(":")
            actions.append((float(at), "stop_cell", float(length)))
    except ValueError:
        p.error("--signal-firmware takes TERM:T or KILL:T, --stop-cell T:S (seconds)")
    if args.vision_freeze_ms is not None and not 10.0 <= args.vision_freeze_ms <= 450.0:
        p.error("--vision-freeze-ms must be in 10..450 (below the config's vision_stop_ms, 500)")
    if not os.path.isfile(args.tracker_config):
        p.error(f"--tracker-config {args.tracker_config}: no such file")
    if args.kill_vision is not None:
        if args.vision == "cell":
            p.error("--kill-vision needs a vision process of its own: --vision relay or visp")
        actions.append((args.kill_vision, "kill_vision", "KILL"))
    if not 0 <= args.port_offset <= 30000:
        p.error("--port-offset must be in 0..30000")
    build = os.environ.get("ISC_BUILD_DIR", os.path.join(ROOT, "build", "release"))
    programs = {"cell": os.path.join(build, "tools", "isc-cell"), "firmware": os.path.join(build, "firmware", "isc-firmware"),
                "record": os.path.join(build, "tools", "isc-record")}
    if args.vision == "relay":
        programs["vision"] = os.path.join(build, "tools", "vision_sim", "isc-vision-sim")
    elif args.vision == "visp":
        programs["vision"] = os.path.join(build, "tools", "visp_tracker", "isc-visp-tracker")
    for name, path in programs.items():
        if not os.access(path, os.X_OK):
            print(f"run-bench: no {path} (build it: cmake --build {build} --target {os.path.basename(path)})",
                  file=sys.stderr)
            return 1
    out = args.out
    os.makedirs(out, exist_ok=True)
    scenario_text = open(args.scenario).read()
    m = re.search(r"^duration_s\s*=\s*([0-9.eE+-]+)", scenario_text, re.M)
    duration = args.duration or (float(m.group(1)) if m else None)
    if not duration:
        p.error("the scenario has no duration_s: give --duration")
    tag = f"{os.getpid()}"
    config_text, changes = bench_config(args, tag, scenario_text)
    config_path = os.path.join(out, "cell.toml")
    with open(config_path, "w") as f:
        f.write(config_text)
    ring = f"/isc-telemetry-bench-{tag}"
    started_utc = datetime.now(timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
    version_line = subprocess.run([programs["firmware"], "--version"], capture_output=True, text=True).stdout.strip()
    logs = {n: os.path.join(out, f"{n}.log") for n in programs}
    procs = {}
    exits = {}
    expected = {"isc-firmware": 0, "isc-record": 0, "isc-cell": 0}
    if "vision" in programs:
        expected["vision"] = 0
    scene = f"/isc_scene_bench_{tag}"
    vision_shm = f"/isc_vision_bench_{tag}"
    try:
        events = os.path.join(out, "cell_events.jsonl")
        if os.path.exists(events):
            os.remove(events)
        # The cell outlives the firmware (stopped by SIGTERM once the firmware's shutdown is done).
        cell_args = ["--scene-truth", scene] if "vision" in programs else []
        procs["cell"] = subprocess.Popen([programs["cell"], "--config", config_path, "--scenario", args.scenario,
                                          "--out", out, "--duration", repr(duration + 120.0)] + cell_args,
                                         stdout=open(logs["cell"], "w"), stderr=subprocess.STDOUT)
        cell_start = time.monotonic()
        wait_for(lambda: os.path.exists(events) and os.path.getsize(events) > 0 or procs["cell"].poll() is not None,
                 10, "isc-cell did not start", logs["cell"])
        if procs["cell"].poll() is not None:
            raise Failure(f"isc-cell exited with {procs['cell'].returncode} at start-up (see {logs['cell']})")
        # t = 0 of cell_events.jsonl, on CLOCK_MONOTONIC (Python's time.monotonic on Linux).
        m0 = re.search(r"started at CLOCK_MONOTONIC ([0-9.]+) s", open(events).readline())
        if m0:
            cell_start = float(m0.group(1))
        if "vision" in programs:
            gid = str(os.getgid())
            if args.vision == "relay":
                command = [programs["vision"], "--scene", scene, "--name", vision_shm, "--group", gid]
            else:
                command = [programs["vision"], "--config", args.tracker_config,
                           "--source", "sim:" + scene, "--name", vision_shm, "--group", gid]
            procs["vision"] = subprocess.Popen(command, stdout=open(logs["vision"], "w"), stderr=subprocess.STDOUT)
            # The firmware opens the vision segment at start-up: it must exist by then.
            wait_for(lambda: os.path.exists("/dev/shm/" + vision_shm[1:]) or procs["vision"].poll() is not None, 10,
                     f"{os.path.basename(programs['vision'])} did not create {vision_shm}", logs["vision"])
            if procs["vision"].poll() is not None:
                raise Failure(f"the vision process exited with {procs['vision'].returncode} at start-up "
                              f"(see {logs['vision']})")
        procs["firmware"] = subprocess.Popen([programs["firmware"], "--config", config_path, "--duration", repr(duration)],
                                             stdout=open(logs["firmware"], "w"), stderr=subprocess.STDOUT)
        wait_for(lambda: os.path.exists("/dev/shm/" + ring[1:]) or procs["firmware"].poll() is not None, 10,
                 "isc-firmware did not create its telemetry ring", logs["firmware"])
        if procs["firmware"].poll() is not None:
            raise Failure(f"isc-firmware exited with {procs['firmware'].returncode} at start-up (see {logs['firmware']})")
        procs["record"] = subprocess.Popen([programs["record"], "--name", ring, "--out", os.path.join(out, "telemetry.csv"),
                                            "--every", str(args.every)],
                                           stdout=open(logs["record"], "w"), stderr=subprocess.STDOUT)
        # loop_stall faults: the firmware's process stopped (t on isc-cell's clock, from its start).
        stalls = []
        for block in re.split(r"^\[\[fault\]\]", scenario_text, flags=re.M)[1:]:
            if re.search(r'^kind\s*=\s*"loop_stall"', block, re.M):
                at = float(re.search(r"^at_s\s*=\s*([0-9.eE+-]+)", block, re.M).group(1))
                length = float(re.search(r"^duration_s\s*=\s*([0-9.eE+-]+)", block, re.M).group(1))
                stalls.append((at, length))
        deadline = time.monotonic() + duration + 30
        actions += [(at, "stall", length) for at, length in stalls]
        for at, what, arg in sorted(actions):
            while time.monotonic() - cell_start < at and procs["firmware"].poll() is None:
                time.sleep(0.001)
            if procs["firmware"].poll() is not None:
                break
            applied = time.monotonic() - cell_start
            if what == "stall":
                procs["firmware"].send_signal(signal.SIGSTOP)
                time.sleep(arg)
                procs["firmware"].send_signal(signal.SIGCONT)
            elif what == "signal":
                procs["firmware"].send_signal(signal.SIGTERM if arg == "TERM" else signal.SIGKILL)
                if arg == "KILL":
                    expected["isc-firmware"] = -signal.SIGKILL
            elif what == "kill_vision":
                procs["vision"].send_signal(signal.SIGKILL)
                expected["vision"] = -signal.SIGKILL
            elif what == "stop_cell":
                procs["cell"].send_signal(signal.SIGSTOP)
                time.sleep(arg)
                procs["cell"].send_signal(signal.SIGCONT)
            print(f"run-bench: {what} {arg} at {applied:.3f} s", flush=True)
        try:
            exits["isc-firmware"] = procs["firmware"].wait(timeout=max(1.0, deadline - time.monotonic()))
        except subprocess.TimeoutExpired:
            raise Failure(f"isc-firmware did not end within --duration + 30 s (see {logs['firmware']})")
        try:
            # It ends when the firmware's ring goes (a killed firmware leaves it: then SIGTERM).
            exits["isc-record"] = procs["record"].wait(timeout=10 if expected["isc-firmware"] == 0 else 1)
        except subprocess.TimeoutExpired:
            exits["isc-record"] = stop(procs["record"], "isc-record", logs["record"])
        time.sleep(0.3)  # the drives' reaction to the firmware's end (heartbeat consumer) into the record
        if "vision" in procs:
            exits["vision"] = stop(procs["vision"], "the vision process", logs["vision"])
        exits["isc-cell"] = stop(procs["cell"], "isc-cell", logs["cell"])
        for segment in (ring, vision_shm):  # a killed firmware's ring, a vision process's segment
            if "vision" in procs or segment == ring:
                if os.path.exists("/dev/shm/" + segment[1:]):
                    os.remove("/dev/shm/" + segment[1:])
    except Failure as e:
        for name, proc in procs.items():
            if proc.poll() is None:
                proc.send_signal(signal.SIGCONT)
                try:
                    stop(proc, name, logs[name], timeout=5)
                except Failure:
                    pass
        for segment in (ring, vision_shm) if "vision" in procs else (ring,):
            try:
                os.remove("/dev/shm/" + segment[1:])
            except OSError:
                pass
        print(f"run-bench: {e}", file=sys.stderr)
        return 1
    rows = read_telemetry(os.path.join(out, "telemetry.csv"))
    cell_summary = {}
    try:
        cell_summary = json.load(open(os.path.join(out, "cell_summary.json")))
    except (OSError, ValueError) as e:
        print(f"run-bench: {out}/cell_summary.json: {e}", file=sys.stderr)
    summarise(args, out, rows, cell_summary, open(logs["firmware"]).read(), config_text, scenario_text, version_line,
              changes, exits, started_utc, actions)
    bad = {k: v for k, v in exits.items() if v != expected[k]}
    print(f"run-bench: {len(rows)} telemetry rows, exit codes {exits}; {out}/summary.json")
    if bad:
        print(f"run-bench: non-zero exit codes {bad} (logs in {out})", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())

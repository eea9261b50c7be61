"""The bench end to end (tools/run-bench): isc-cell, isc-firmware (hal = "hardware",
over real sockets on 127.0.0.1) and isc-record, a short scenario in real time that names the
experiments' system config (short_bench_experiment.toml): the firmware runs that controller
with the bench's hardware tables (run-bench's graft; the fault tests run config/bench/cell.toml). Asserts the contract (isc-sim's telemetry columns and summary keys), that u
progressed, and what the drives did *at the device end* (cell_events.jsonl): every drive
of both arms went operation_enabled, then quick_stop_active or switch_on_disabled when the
firmware stopped; the gripper arm's drives were configured with the heartbeat consumer (SDO 0x601/0x581 and the
host's heartbeat 0x77F in the firmware's candump log, which also holds both directions).

Tolerated, for a loaded shared 2-core host without real time (its CPU quota throttles a
process for 100-150 ms during a parallel build): the stall bound raised to 500 ms, the
deadline-miss limit to 1000 and every link, heartbeat and drive-watchdog timeout to 400 ms
(run-bench's documented overrides; the cell's 5 ms and 50 ms are not this host's); start-up waits up to 10 s; u is only asked
to progress (>= 0.02 over the run), not to reach a value.
  run_bench_test.py SOURCE_DIR BUILD_DIR
"""
import json
import os
import re
import subprocess
import sys
import tempfile

from bench_report import fail  # beside this script

src, build = sys.argv[1], sys.argv[2]


def sim_keys():
    """isc-sim's summary keys, from isc-sim itself on a short scenario: the contract is its."""
    with tempfile.TemporaryDirectory() as run:
        subprocess.run([os.path.join(build, "tools", "isc-sim"), "--scenario",
                        os.path.join(src, "tests", "tools", "sim", "short.toml"), "--out", run, "--every", "100",
                        "--no-plots"], check=True, capture_output=True, timeout=120)
        return list(json.load(open(os.path.join(run, "summary.json"))).keys())


SIM_KEYS = sim_keys()


with tempfile.TemporaryDirectory() as out:
    env = dict(os.environ, ISC_BUILD_DIR=build)
    offset = 10000 + (os.getpid() % 400) * 50  # this run's own ports (127.0.0.1 only)
    r = subprocess.run([os.path.join(src, "tools", "run-bench"), "--scenario",
                        os.path.join(src, "tests", "tools", "bench", "short_bench_experiment.toml"), "--out", out,
                        "--stall-limit-ms", "500", "--deadline-miss-limit", "1000", "--timeouts-ms", "400",
                        "--port-offset", str(offset), "--candump"],
                       env=env, capture_output=True, text=True, timeout=120)
    print(r.stdout, r.stderr)
    if r.returncode != 0:
        fail(f"run-bench exited {r.returncode}", out)
    summary = json.load(open(os.path.join(out, "summary.json")))
    missing = [k for k in SIM_KEYS if k not in summary]
    if missing:
        fail(f"summary.json lacks isc-sim's keys {missing}")
    # The scenario's system config ran, on the bench's devices (run-bench's graft).
    if summary["bench"]["config_changes"].get("system") != "config/sim.toml":
        fail(f"the scenario's system config was not used: {summary['bench']['config_changes']}")
    ran = open(os.path.join(out, "cell.toml")).read()
    if not re.search(r'^hal = "hardware"', ran, re.M) or "k_tau = [1500.0" not in ran or "[hardware.haptic]" not in ran:
        fail("DIR/cell.toml is config/sim.toml with the bench's hardware tables")
    header = open(os.path.join(out, "telemetry.csv")).readline().strip().split(",")
    tail = ["deadline_misses", "missed_periods", "img_g_x", "img_g_y", "img_o_x", "img_o_y", "img_mid_x", "img_mid_y",
            "img_spread", "lambda_A_1", "lambda_A_2", "lambda_A_3", "lambda_A_ang_1", "lambda_A_ang_2", "lambda_A_ang_3"]
    if header[:6] != ["t", "u", "lambda_1", "lambda_2", "lambda_3", "lambda_u"] or header[-len(tail):] != tail:
        fail(f"telemetry.csv columns are not isc-sim's: {header}")
    cell_header = open(os.path.join(out, "cell.csv")).readline().strip().split(",")
    cell_columns = (["t"] + [f"gripper_q{j}" for j in range(1, 7)] + [f"camera_q{j}" for j in range(1, 7)]
                    + [f"device_y{i}" for i in range(1, 5)] + [f"device_force{i}" for i in range(1, 5)]
                    + ["deadman", "estop", "haptic_link_up"] + [f"gripper_state{j}" for j in range(1, 7)]
                    + [f"camera_state{j}" for j in range(1, 7)])
    if cell_header != cell_columns:
        fail(f"cell.csv's columns are not docs/bench.md's: {cell_header}")
    rows = open(os.path.join(out, "telemetry.csv")).read().splitlines()[1:]
    u0 = float(rows[0].split(",")[1])
    if not (summary["u_final"] is not None and summary["u_final"] >= u0 + 0.02):
        fail(f"u did not progress: {u0} -> {summary['u_final']} (faults {summary['faults']})", out)
    events = [json.loads(line) for line in open(os.path.join(out, "cell_events.jsonl"))]
    for e in events:
        if set(e) != {"t", "device", "event"}:
            fail(f"an event that is not {{t, device, event}}: {e}")
    for arm in ("gripper_arm", "camera_arm"):
        for j in range(1, 7):
            device = f"{arm}.joint{j}"
            seen = [e for e in events if e["device"] == device]
            enabled = [e["t"] for e in seen if e["event"] == "operation_enabled"]
            if not enabled:
                fail(f"{device} never operation_enabled at the device end: {seen}")
            stopped = [e["t"] for e in seen
                       if e["event"] in ("quick_stop_active", "switch_on_disabled") and e["t"] > enabled[0]]
            if not stopped:
                fail(f"{device} not stopped (quick stop / disabled) after the firmware stopped: {seen}")
    # The bus as the firmware saw it, in candump's format, both directions: RPDO1 and SYNC
    # sent, TPDO1 and heartbeats received.
    lines = open(os.path.join(out, "can0.log")).read().splitlines()
    if not lines or not all(re.match(r"^\(\d+\.\d{6}\) can0 [0-9A-F]{3}#([0-9A-F]{2})*$", l) for l in lines):
        fail(f"can0.log is not a candump log: {lines[:3]}")
    ids = {l.split()[2].split("#")[0] for l in lines}
    for cob in ("201", "080", "181", "701", "601", "581", "77F"):
        if cob not in ids:
            fail(f"can0.log has no frame {cob} (ids {sorted(ids)[:20]})")
    print(f"bench: u {u0:.3f} -> {summary['u_final']:.3f}, {summary['ticks']} ticks, faults {summary['faults']}, "
          f"{len(events)} cell events")

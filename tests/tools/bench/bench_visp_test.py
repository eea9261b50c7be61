"""The bench with the ViSP tracker as its own process (tools/run-bench --vision visp, issue #18;
docs/bench.md, "The vision process"): isc-cell publishes only what the camera sees (the scene
truth segment), isc-visp-tracker renders the camera's image of the AprilTags, tracks them and
is the vision writer, and isc-firmware (hal = "hardware") runs short_bench_experiment.toml on
its poses. Asserts: every program exits 0 (no vision_lost, no latched stop), the tracker kept
at least 10 frames a second of the cell's 25 and saw the object and the gripper in at least
80 % of its frames, and u progressed as in the bench test (>= 0.02).

This host shares two cores between the tracker, the firmware and the cell: the tracker runs
config/vision/tracker_bench.toml (quads at 2/3 resolution, one render sample per pixel) and
the firmware's vision_freeze_ms is raised to 200 ms (the tracker's poses arrive 80-120 ms
after capture here; docs/bench.md has the figures), with the bench tests' other overrides.
  bench_visp_test.py SOURCE_DIR BUILD_DIR
"""
import json
import os
import re
import subprocess
import sys
import tempfile

from bench_report import fail  # beside this script

src, build = sys.argv[1], sys.argv[2]


with tempfile.TemporaryDirectory() as out:
    env = dict(os.environ, ISC_BUILD_DIR=build)
    offset = 10000 + (os.getpid() % 400) * 50
    scenario = os.path.join(src, "tests", "tools", "bench", "short_bench_experiment.toml")
    r = subprocess.run([os.path.join(src, "tools", "run-bench"), "--scenario", scenario, "--out", out,
                        "--vision", "visp", "--tracker-config", os.path.join(src, "config", "vision", "tracker_bench.toml"),
                        "--vision-freeze-ms", "200", "--stall-limit-ms", "500", "--deadline-miss-limit", "1000",
                        "--timeouts-ms", "400", "--port-offset", str(offset)],
                       env=env, capture_output=True, text=True, timeout=150)
    print(r.stdout, r.stderr)
    summary = json.load(open(os.path.join(out, "summary.json")))
    exits = summary["bench"]["exit_codes"]
    if r.returncode != 0 or any(code != 0 for code in exits.values()):
        fail(f"run-bench {r.returncode}, exit codes {exits} (faults {summary['faults']})", out)
    if summary["bench"]["config_changes"].get("safety.vision_freeze_ms") != "200.0":
        fail(f"the freeze bound was not raised: {summary['bench']['config_changes']}", out)
    log = open(os.path.join(out, "vision.log")).read()
    m = re.search(r"isc-visp-tracker: (\d+) frames, (\d+) samples published .*object seen in (\d+), gripper in (\d+)", log)
    if not m:
        fail("the tracker's closing line is missing", out)
    frames, published, objects, grippers = (int(g) for g in m.groups())
    duration = 12.0
    if frames < 10 * duration or published != frames:
        fail(f"the tracker kept {frames} frames ({published} published) in {duration} s: below 10 a second", out)
    if objects < 0.8 * frames or grippers < 0.8 * frames:
        fail(f"seen in too few frames: object {objects}, gripper {grippers} of {frames}", out)
    rows = open(os.path.join(out, "telemetry.csv")).read().splitlines()[1:]
    u0 = float(rows[0].split(",")[1])
    if not (summary["u_final"] is not None and summary["u_final"] >= u0 + 0.02):
        fail(f"u did not progress: {u0} -> {summary['u_final']} (faults {summary['faults']})", out)
    print(f"bench with the ViSP tracker: ok ({frames} frames in {duration} s, object seen in {objects}, gripper in "
          f"{grippers}; u {u0:.4f} -> {summary['u_final']:.4f}; exit codes {exits})")

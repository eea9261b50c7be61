#!/usr/bin/env bash
# isc-sim's contract: two runs of the same scenario give byte-identical outputs (summary.json
# differs only in started_utc); the summary carries the run's provenance and no sentinel; an
# output path with spaces and quotes is just a path (every level created, nothing executed);
# a bad scenario exits 2 naming the key; an output that cannot be written exits 1 naming it.
set -euo pipefail
sim="$1"
here="$(cd "$(dirname "$0")" && pwd)"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
"$sim" --scenario "$here/short.toml" --out "$out/a" --every 1 --no-plots
"$sim" --scenario "$here/short.toml" --out "$out/b" --every 1 --no-plots
for f in telemetry.csv scene.json plan_costs.csv scene.csv device.csv; do
  cmp "$out/a/$f" "$out/b/$f" || fail "$f differs between two runs"
done
# The lossy, jittered link is seeded: the same scenario, the same bytes; another seed, others.
"$sim" --scenario "$here/fault_haptic_loss.toml" --out "$out/l1" --every 1 --no-plots
"$sim" --scenario "$here/fault_haptic_loss.toml" --out "$out/l2" --every 1 --no-plots
sed 's/^seed = 11$/seed = 12/' "$here/fault_haptic_loss.toml" > "$out/other_seed.toml"
"$sim" --scenario "$out/other_seed.toml" --out "$out/l3" --every 1 --no-plots
for f in telemetry.csv device.csv; do
  cmp "$out/l1/$f" "$out/l2/$f" || fail "$f differs between two runs of a lossy link"
done
! cmp -s "$out/l1/telemetry.csv" "$out/l3/telemetry.csv" || fail "another loss seed gave the same run"
# The host's own timing (compute per tick) and the start time are the only keys that vary.
varying='"started_utc"|"compute_over_period_ticks"|"max_tick_compute_us"'
cmp <(grep -Ev "$varying" "$out/a/summary.json") <(grep -Ev "$varying" "$out/b/summary.json") ||
  fail "summary.json differs between two runs beyond started_utc and the compute timing"
lines=$(wc -l < "$out/a/telemetry.csv")
[[ $lines -eq 3001 ]] || fail "expected 3001 telemetry lines, got $lines"
grep -q '"kind": "vision_stale"' "$out/a/summary.json" || fail "the injected dropout is not in the summary"

# The pictures' inputs: scene.csv at 10 Hz with the control points and the path; scene.json
# keeps its first keys and adds the geometry and the events (the dropout among them).
python3 - "$out/a" <<'PY'
import csv, json, sys
d = sys.argv[1]
scene = json.load(open(d + "/scene.json"))
assert list(scene)[:2] == ["object", "snapshots"], list(scene)[:2]
for key in ("object_pose", "camera_arm_base", "flange_to_camera", "shapes", "joint_limits", "robot_models", "events"):
    assert key in scene, "scene.json lacks " + key
kinds = [e["kind"] for e in scene["events"]]
assert "vision_stale" in kinds and kinds[-1] == "end", kinds
rows = list(csv.DictReader(open(d + "/scene.csv")))
n = scene["control_points"]
assert f"cp_{n}_z" in rows[0] and "path_40_z" in rows[0] and "proj_o_y" in rows[0], list(rows[0])[:5]
dt = [float(b["t"]) - float(a["t"]) for a, b in zip(rows, rows[1:])]
assert all(abs(x - 0.1) < 1e-9 for x in dt), "scene.csv is not at 10 Hz"
# From the first estimate (10 frames at 25 Hz + 45 ms: 0.405 s) to the end of the 3 s run.
assert len(rows) >= int((3.0 - 0.405) * 10), len(rows)
print(f"scene files: {len(rows)} rows at 10 Hz, events {kinds}")
PY

# Provenance, valid JSON, no sentinel.
python3 - "$out/a/summary.json" "$here/short.toml" <<'PY'
import hashlib, json, re, sys
s = json.load(open(sys.argv[1]))
scenario = open(sys.argv[2], "rb").read()
assert re.fullmatch(r"\d+\.\d+\.\d+", s["isc_version"]), s["isc_version"]
assert re.fullmatch(r"([0-9a-f]{40}(-dirty)?|unknown)", s["git_commit"]), s["git_commit"]
assert s["scenario_sha256"] == hashlib.sha256(scenario).hexdigest(), "scenario_sha256 is not the file's"
assert re.fullmatch(r"[0-9a-f]{64}", s["system_config_sha256"]), s["system_config_sha256"]
assert re.fullmatch(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ", s["started_utc"]), s["started_utc"]
for key in ("ticks", "u_final", "final_distance_error_m", "final_pointing_error_rad", "max_H", "max_H_traj",
            "min_joint_margin_rad", "initial_tank_J", "min_tank_J", "energy_to_operator_J", "energy_dissipated_J",
            "deadline_misses", "faults", "faults_dropped", "object_position_m", "approach_distance_m",
            "max_planned_H_JL", "max_planned_H_S", "min_planned_joint_margin_rad", "haptic_coupling",
            "device_min_tank_J", "max_haptic_round_trip_ms", "haptic_commands_dropped", "haptic_states_dropped",
            "final_error_to_original_goal_m", "final_error_to_original_goal_rad", "goal_drift_m", "goal_drift_rad"):
    assert key in s, "missing key " + key
# Lock-step measures no deadline: the contract's key is there, null, never a literal 0; what
# lock-step can count is the compute time over the period.
assert s["deadline_misses"] is None, f"deadline_misses = {s['deadline_misses']!r}: not measured in lock-step, null"
assert isinstance(s["compute_over_period_ticks"], int) and s["compute_over_period_ticks"] >= 0, s["compute_over_period_ticks"]
for key, v in s.items():
    assert not (isinstance(v, float) and abs(v) >= 1e8), f"{key} = {v}: a sentinel reached the output"
print("summary: provenance and keys ok")
PY

# A path with a space, quotes and shell syntax: created level by level, nothing executed.
weird="$out/with space/it's \"quoted\" \$(touch $out/pwned) \`touch $out/pwned2\`/deeper"
"$sim" --scenario "$here/short.toml" --out "$weird" --every 100 --animate || fail "isc-sim failed on an odd --out"
[[ -s "$weird/summary.json" && -s "$weird/telemetry.csv" ]] || fail "outputs missing under the odd --out"
for png in commands_cues_costs scene joints haptics image_plane; do
  [[ -s "$weird/$png.png" ]] || fail "$png.png missing under the odd --out"
done
# --animate: an MP4 through ffmpeg (a GIF where there is none), with frames in it.
anim=""
for f in "$weird/run.mp4" "$weird/run.gif"; do [[ -f $f ]] && anim="$f" && break; done
[[ -n $anim && $(stat -c %s "$anim") -gt 10000 ]] || fail "--animate wrote no animation"
if command -v ffprobe >/dev/null; then
  frames=$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames -of csv=p=0 "$anim")
  (( frames >= 20 )) || fail "the animation has $frames frames"
  echo "ok   --animate: $(basename "$anim"), $frames frames"
fi
set +e
"$sim" --scenario "$here/short.toml" --out "$out/d" --no-plots --animate 2>/dev/null
rc=$?
set -e
[[ $rc -eq 2 ]] || fail "--animate with --no-plots exited $rc, not 2"
[[ ! -e $out/pwned && ! -e $out/pwned2 ]] || fail "a command in --out was executed"

set +e
msg=$("$sim" --scenario "$here/bad_key.toml" --out "$out/c" --no-plots 2>&1)
rc=$?
set -e
[[ $rc -eq 2 ]] || fail "bad scenario exit code $rc"
grep -q 'hand\[0\].lamda' <<<"$msg" || fail "message does not name the key: $msg"

# A bad scenario exits 2 and names the key: refused SCENARIO-TEXT KEY-PATH.
refused() {
  printf '%s\n' "$1" > "$out/refused.toml"
  set +e
  msg=$("$sim" --scenario "$out/refused.toml" --out "$out/d" --no-plots 2>&1)
  rc=$?
  set -e
  [[ $rc -eq 2 ]] || fail "$1: exit code $rc"
  grep -qF "$2" <<<"$msg" || fail "$1: the message does not name $2: $msg"
}
# The haptic link's keys: each validated, each only on its kinds, the key named (exit 2).
bad_fault() {  # bad_fault KEY TOML-LINES...
  local key="$1"; shift
  refused "$(printf 'duration_s = 1.0\n[[fault]]\nat_s = 0.1\nduration_s = 0.2\n'; printf '%s\n' "$@")" "fault[0].$key"
}
bad_fault loss 'kind = "haptic_loss"' 'loss = 1.5'
bad_fault loss 'kind = "haptic_loss"'
bad_fault loss 'kind = "haptic_delay"' 'delay_ms = 10.0' 'loss = 0.2'
bad_fault jitter_ms 'kind = "haptic_loss"' 'loss = 0.2' 'jitter_ms = 80.0'
bad_fault jitter_ms 'kind = "vision_dropout"' 'jitter_ms = 1.0'
bad_fault delay_up_ms 'kind = "haptic_delay"' 'delay_up_ms = 300.0'
bad_fault delay_down_ms 'kind = "haptic_loss"' 'loss = 0.1' 'delay_down_ms = 5.0'
bad_fault delay_ms 'kind = "haptic_delay"'
bad_fault seed 'kind = "haptic_loss"' 'loss = 0.1' 'seed = 0'
bad_fault seed 'kind = "drive_fault"' 'seed = 3'
# At a shorter period the simulated link holds less time in flight (511 periods).
sed 's/^period_s = .*/period_s = 0.0002/' "$here/../../../config/sim.toml" > "$out/fast_system.toml"
refused "$(printf 'duration_s = 1.0\nsystem = "%s"\n[[fault]]\nat_s = 0.1\nduration_s = 0.2\nkind = "haptic_delay"\ndelay_ms = 150.0\n' \
  "$out/fast_system.toml")" "fault[0].delay_ms"  # a delay beyond the link's capacity at 5 kHz
echo "haptic link keys: validated, each named"
# The camera's [vision] keys: ranged, the noise only for the ideal tracker, latency x rate
# within the frames the cell keeps in flight; each named (exit 2).
bad_vision() {  # bad_vision KEY TOML-LINES...
  local key="$1"; shift
  refused "$(printf 'duration_s = 1.0\n[vision]\n'; printf '%s\n' "$@")" "vision.$key"
}
bad_vision rate_hz 'rate_hz = 0.5'
bad_vision latency_ms 'latency_ms = -1.0'
bad_vision latency_ms 'rate_hz = 100.0' 'latency_ms = 200.0'
bad_vision position_noise_m 'position_noise_m = 0.5'
bad_vision angle_noise_rad 'source = "visp"' 'angle_noise_rad = 0.001'
echo "vision keys: validated, each named"
# A fault only the bench applies on the wire (docs/bench.md) is refused, not silently ignored.
printf 'duration_s = 1.0\n[[fault]]\nat_s = 0.5\nduration_s = 0.1\nkind = "estop"\n' > "$out/estop.toml"
set +e
msg=$("$sim" --scenario "$out/estop.toml" --out "$out/e" --no-plots 2>&1)
rc=$?
set -e
[[ $rc -eq 2 ]] || fail "a bench-only fault kind: exit code $rc"
grep -q '"estop" is applied on the wire by the bench' <<<"$msg" || fail "message does not name the kind: $msg"

set +e
msg=$("$sim" --scenario "$here/short.toml" --out /proc/isc-sim-cannot-write --no-plots 2>&1)
rc=$?
set -e
[[ $rc -eq 1 ]] || fail "unwritable --out exit code $rc"
grep -q '/proc/isc-sim-cannot-write' <<<"$msg" || fail "message does not name the directory: $msg"
echo "isc-sim contract: ok"

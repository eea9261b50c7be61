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
for f in telemetry.csv scene.json plan_costs.csv; do
  cmp "$out/a/$f" "$out/b/$f" || fail "$f differs between two runs"
done
# The host's own timing (compute per tick) and the start time are the only keys that vary.
varying='"started_utc"|"compute_over_period_ticks"|"max_tick_compute_us"'
cmp <(grep -Ev "$varying" "$out/a/summary.json") <(grep -Ev "$varying" "$out/b/summary.json") ||
  fail "summary.json differs between two runs beyond started_utc and the compute timing"
lines=$(wc -l < "$out/a/telemetry.csv")
[[ $lines -eq 3001 ]] || fail "expected 3001 telemetry lines, got $lines"
grep -q '"kind": "vision_stale"' "$out/a/summary.json" || fail "the injected dropout is not in the summary"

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
            "max_planned_H_JL", "max_planned_H_S", "min_planned_joint_margin_rad"):
    assert key in s, "missing key " + key
for key, v in s.items():
    assert not (isinstance(v, float) and abs(v) >= 1e8), f"{key} = {v}: a sentinel reached the output"
print("summary: provenance and keys ok")
PY

# A path with a space, quotes and shell syntax: created level by level, nothing executed.
weird="$out/with space/it's \"quoted\" \$(touch $out/pwned) \`touch $out/pwned2\`/deeper"
"$sim" --scenario "$here/short.toml" --out "$weird" --every 100 || fail "isc-sim failed on an odd --out"
[[ -s "$weird/summary.json" && -s "$weird/telemetry.csv" ]] || fail "outputs missing under the odd --out"
[[ -s "$weird/commands_cues_costs.png" && -s "$weird/scene.png" ]] || fail "plots missing under the odd --out"
[[ ! -e $out/pwned && ! -e $out/pwned2 ]] || fail "a command in --out was executed"

set +e
msg=$("$sim" --scenario "$here/bad_key.toml" --out "$out/c" --no-plots 2>&1)
rc=$?
set -e
[[ $rc -eq 2 ]] || fail "bad scenario exit code $rc"
grep -q 'hand\[0\].lamda' <<<"$msg" || fail "message does not name the key: $msg"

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

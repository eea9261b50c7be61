#!/usr/bin/env bash
# isc-sim with [vision] source = "visp" (docs/simulation.md, docs/vision.md): the ViSP
# tracker measures every capture of a 3 s run lock-step (90 frames at the scenario's
# [vision] rate_hz = 30, not the system config's 25), both bodies
# are tracked, two runs give the same bytes, and a tracker configuration that does not exist
# is a bad input (exit 2) naming it.   isc_sim_visp_test.sh ISC_SIM SOURCE_DIR
set -euo pipefail
sim="$1"
src="$2"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
{ cat "$src/tests/tools/sim/short.toml"; printf '\n[vision]\nsource = "visp"\nrate_hz = 30.0\ntracker_config = "%s"\n' \
    "$src/config/vision/tracker.toml"; } > "$out/visp.toml"
for run in a b; do
  "$sim" --scenario "$out/visp.toml" --out "$out/$run" --every 1 --no-plots > "$out/$run.log" 2>&1 ||
    { cat "$out/$run.log"; fail "isc-sim exited $?"; }
done
for f in telemetry.csv device.csv scene.csv; do
  cmp "$out/a/$f" "$out/b/$f" || fail "$f differs between two runs with the ViSP tracker"
done
python3 - "$out/a/summary.json" <<'PY' || exit 1
import json, sys
s = json.load(open(sys.argv[1]))
problems = []
if s.get("vision_source") != "visp":
    problems.append(f"vision_source {s.get('vision_source')}")
if s.get("vision_frames") != 90:
    problems.append(f"vision_frames {s.get('vision_frames')} (90 captures in 3 s at 30 Hz)")
for body in ("object", "gripper"):
    lost = s.get(f"vision_{body}_lost_frames")
    if lost is None or lost > 0:
        problems.append(f"the {body} lost in {lost} frames")
if problems:
    print("FAIL: " + "; ".join(problems))
    sys.exit(1)
print(f"isc-sim with the ViSP tracker: {s['vision_frames']} frames, both bodies tracked in all, same bytes twice")
PY
printf '%s\n[vision]\nsource = "visp"\ntracker_config = "/nonexistent/tracker.toml"\n' "$(cat "$src/tests/tools/sim/short.toml")" \
  > "$out/missing.toml"
set +e
"$sim" --scenario "$out/missing.toml" --out "$out/m" --no-plots 2> "$out/m.err"
code=$?
set -e
[[ $code -eq 2 ]] || fail "a missing tracker configuration exited $code, not 2"
grep -q "/nonexistent/tracker.toml" "$out/m.err" || fail "the error does not name the file: $(cat "$out/m.err")"
echo "ok"

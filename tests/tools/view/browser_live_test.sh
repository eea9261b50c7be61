#!/usr/bin/env bash
# isc-view live against a running isc-firmware --duration: the stream follows the ring at
# >= 30 Hz with time advancing (measured with curl on /api/live); the page in a real browser
# draws frames whose time advances; the firmware stopping is reported, and a firmware started
# again is followed again. A screenshot of the live page is kept as a test artefact.
#   browser_live_test.sh ISC_FIRMWARE ISC_VIEW CONFIG ARTIFACT_DIR PYTHON_WITH_PIL
set -euo pipefail
firmware="$1" view="$2" config_src="$3" artifacts="$4" python_pil="$5"
here="$(cd "$(dirname "$0")" && pwd)"
source "$here/chromium.sh"
find_chromium
work="$(mktemp -d)"
ring="/isc-test-view-$$"
view_pid="" fw=""
trap '[[ -n $view_pid ]] && kill "$view_pid" 2>/dev/null; [[ -n $fw ]] && kill "$fw" 2>/dev/null; rm -rf "$work"; rm -f "/dev/shm/${ring#/}"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
source "$here/view_helpers.sh"
mkdir -p "$artifacts"
sed "s|^shm_name = .*|shm_name = \"$ring\"|" "$config_src" > "$work/cell.toml"
status() { python3 -c "import json,sys,urllib.request as u; print(json.load(u.urlopen(sys.argv[1]+'/api/status'))[sys.argv[2]])" "$view_url" "$1"; }
wait_state() {
  for _ in $(seq 150); do [[ $(status state) == "$1" ]] && return 0; sleep 0.05; done
  fail "isc-view never reported '$1' (it says $(status state): $(status detail))"
}

# The viewer first: it waits for the firmware, then follows it.
start_view "$work/view.log" --live --ring "$ring" --config "$work/cell.toml"
wait_state waiting
"$firmware" --config "$work/cell.toml" --duration 60 > "$work/firmware.log" 2>&1 &
fw=$!
wait_state following

# The stream, as the page gets it: 2 s of /api/live.
timeout 2 curl -s -N "$view_url/api/live" > "$work/sse.txt" || true
python3 - "$work/sse.txt" <<'PY'
import json, sys
frames = [json.loads(l[6:]) for l in open(sys.argv[1]) if l.startswith("data: ") and '"frame"' in l[:20]]
t = [f["frame"]["t"] for f in frames]
rate = len(frames) / 2.0
assert rate >= 30, f"the live stream gave {len(frames)} frames in 2 s ({rate:.0f} Hz < 30 Hz)"
assert all(b > a for a, b in zip(t, t[1:])), "the stream's time does not advance"
assert len(frames[-1]["pose"]["gripper_arm"]) == 9
print(f"ok   /api/live: {len(frames)} frames in 2 s ({rate:.0f} Hz), t {t[0]:.3f} -> {t[-1]:.3f} s")
PY

# The page in a real browser draws frames whose time advances.
open_page "$view_url/?test=live&frames=40" "$work/report.json" "$artifacts/live.png" || fail "the live page did not finish its test"
python3 - "$work/report.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
assert not r["errors"], r["errors"]
live = r["live"]
assert live["frames_drawn"] >= 10, live
assert live["t_last"] > live["t_first"], f"the page's time does not advance: {live}"
assert len(r["steps"][-1]["q_shown"]) == 6 and r["webgl"], r
print(f"ok   the page drew {live['frames_drawn']} frames ({live['frames_received']} received), t {live['t_first']:.3f} -> {live['t_last']:.3f} s")
PY
check_screenshot "$artifacts/live.png"

# The firmware stops: reported, no crash; started again: followed again, as a new run.
t_before=$(status t_last)
kill -INT "$fw"
wait "$fw" || true
fw=""
wait_state waiting
"$firmware" --config "$work/cell.toml" --duration 60 > "$work/firmware2.log" 2>&1 &
fw=$!
wait_state following
[[ $(status attaches) -eq 2 ]] || fail "not attached again: $(status attaches) attaches"
t1=$(status t_last); sleep 0.5; t2=$(status t_last)
python3 -c "import sys; a, b, before = map(float, sys.argv[1:]); assert a < before < 1e9 and b > a, (a, b, before)" \
  "$t1" "$t2" "$t_before" || fail "after the restart ($t_before s) the new run's time does not advance ($t1 -> $t2)"
echo "ok   firmware stopped and restarted: reported, followed again (t $t1 -> $t2 s)"
kill -INT "$fw"
wait "$fw" || true
fw=""
stop_view || fail "isc-view did not stop with 0 on SIGTERM"
echo "isc-view live: ok"

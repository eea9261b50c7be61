#!/usr/bin/env bash
# isc-view in a real browser, on a replay of a short isc-sim run: the page steps to stated
# times, jumps to the next event and plays; at each step it reports what it shows (the
# gripper arm's displayed joint angles, the time, the drawn flange of the 3D arm), and that is
# compared with the CSV row nearest to the time and with isc-kin's FK of its joints. Then a
# screenshot, checked not blank, kept as a test artefact.
#   browser_replay_test.sh ISC_SIM ISC_VIEW ISC_KIN SCENARIO ARTIFACT_DIR PYTHON_WITH_PIL
set -euo pipefail
sim="$1" view="$2" kin="$3" scenario="$4" artifacts="$5" python_pil="$6"
here="$(cd "$(dirname "$0")" && pwd)"
source "$here/chromium.sh"
find_chromium
work="$(mktemp -d)"
view_pid=""
trap '[[ -n $view_pid ]] && kill "$view_pid" 2>/dev/null; rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
source "$here/view_helpers.sh"
mkdir -p "$artifacts"

"$sim" --scenario "$scenario" --out "$work/run" --every 10 --no-plots
start_view "$work/view.log" --replay "$work/run"
steps="0.5,1.26,1.9,next,next,0.3,play:10"
open_page "$view_url/?test=steps&steps=$steps" "$work/report.json" || fail "the page did not finish its test"
python3 - "$work/report.json" "$work/run/telemetry.csv" "$kin" "$view_url" <<'PY'
import csv, json, math, subprocess, sys, urllib.request
report, rows, kin, url = json.load(open(sys.argv[1])), list(csv.DictReader(open(sys.argv[2]))), sys.argv[3], sys.argv[4]
assert not report["errors"], report["errors"]
assert report["ready"] and report["webgl"], report
times = [float(r["t"]) for r in rows]
events = json.load(urllib.request.urlopen(url + "/api/events"))
nearest = lambda t: min(range(len(times)), key=lambda i: (abs(times[i] - t), i))
previous, jumped_to = None, -math.inf
for step in report["steps"]:
    asked = step["asked"]
    if asked == "next":
        # From the event last jumped to (its row may be shown a little before it); after the
        # last event, the end of the run.
        later = [e["t"] for e in events if e["t"] > max(previous, jumped_to) + 1e-6]
        expected_t = later[0] if later else times[-1]
        jumped_to = expected_t
    elif asked.startswith("play"):
        assert step["t_shown"] > previous + 0.05, f"play did not move the time: {previous} -> {step['t_shown']}"
        expected_t = step["t_shown"]
    else:
        expected_t = float(asked)
    row = rows[nearest(expected_t)]
    assert step["t_shown"] == float(row["t"]), f"{asked}: shows t = {step['t_shown']}, the nearest row is {row['t']}"
    q = [float(row[f"q_{i}"]) for i in range(1, 7)]
    assert step["q_shown"] == q, f"{asked}: the page shows q = {step['q_shown']}, the CSV row says {q}"
    # What a person reads: degrees to two decimals.
    assert all(abs(float(s.rstrip("°")) - math.degrees(v)) <= 0.005 + 1e-9 for s, v in zip(step["q_text"], q)), step["q_text"]
    fk = [float(v) for v in subprocess.run([kin, "fk", *map(repr, q)], check=True, capture_output=True, text=True).stdout.split()[:3]]
    assert all(abs(a - b) < 1e-9 for a, b in zip(step["flange_drawn"], fk)), f"{asked}: drawn flange {step['flange_drawn']}, FK {fk}"
    print(f"ok   step {asked:>6}: t = {step['t_shown']:.3f} s, q = {[round(v, 4) for v in q]}, flange drawn at FK")
    previous = step["t_shown"]
moving = {tuple(s["q_shown"]) for s in report["steps"]}
assert len(moving) >= 3, "the gripper arm did not move between the steps: the test would not tell rows apart"
kinds = [e["kind"] for e in events]
assert report["events"] == len(events) and "vision_stale" in kinds, kinds
# Every joint of both arms is plotted (against its limits), with data.
joints = [f"q{i}" for i in range(1, 7)] + [f"qc{i}" for i in range(1, 7)]
missing = [j for j in joints if j not in report["plot_ids"]]
assert not missing, f"joint plots without data: {missing} (plots with data: {report['plot_ids']})"
print(f"page: {report['plots']} plots (both arms' 12 joints with data), events {kinds}")
PY
open_page "$view_url/?t=2.5&test=steps&steps=2.5" "$work/shot.json" "$artifacts/replay.png" || fail "no screenshot"
check_screenshot "$artifacts/replay.png"
stop_view
echo "isc-view in the browser (replay): ok"

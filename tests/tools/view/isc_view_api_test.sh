#!/usr/bin/env bash
# isc-view's API on a replay of a short isc-sim run: /api/frame?t= is the telemetry row nearest
# to t keyed by the CSV's column names; /api/events lists the injected fault and the run's
# events with t and kind; /api/pose's gripper-arm flange is isc-kin's FK of that row's joints;
# bad queries are 400s; the page and three.js are served from the build (no CDN). Exit codes:
# SIGTERM 0, a port in use or an unreadable folder 1 with the reason, bad arguments 2.
#   isc_view_api_test.sh ISC_SIM ISC_VIEW ISC_KIN SCENARIO
set -euo pipefail
sim="$1" view="$2" kin="$3" scenario="$4"
here="$(cd "$(dirname "$0")" && pwd)"
work="$(mktemp -d)"
view_pid=""
trap '[[ -n $view_pid ]] && kill "$view_pid" 2>/dev/null; rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
source "$here/view_helpers.sh"

"$sim" --scenario "$scenario" --out "$work/run" --every 10 --no-plots
start_view "$work/view.log" --replay "$work/run"
echo "isc-view at $view_url"

python3 - "$view_url" "$work/run" "$kin" <<'PY'
import csv, json, math, subprocess, sys, urllib.error, urllib.request
url, run, kin = sys.argv[1:]
get = lambda path: json.load(urllib.request.urlopen(url + path, timeout=10))
rows = list(csv.DictReader(open(run + "/telemetry.csv")))
columns = list(rows[0])
times = [float(r["t"]) for r in rows]
for asked in (0.0, 0.73, 1.5, 2.2, 2.95, 99.0, -5.0):
    frame = get(f"/api/frame?t={asked}")
    assert list(frame) == columns, "frame keys are not the CSV's columns in order"
    best = min(range(len(times)), key=lambda i: (abs(times[i] - asked), i))
    for k in columns:
        want = float(rows[best][k])
        # nan in the CSV (no value, e.g. img_* before the first vision sample) is JSON null.
        assert frame[k] == want or (frame[k] is None and math.isnan(want)), \
            f"t={asked}: {k} = {frame[k]}, the CSV row says {rows[best][k]}"
    pose = get(f"/api/pose?t={asked}")
    q = [rows[best][f"q_{i}"] for i in range(1, 7)]
    fk = subprocess.run([kin, "fk", *q], check=True, capture_output=True, text=True).stdout.split()
    flange = pose["gripper_arm"][7]
    assert all(abs(float(a) - b) < 1e-9 for a, b in zip(fk[:3], flange)), f"flange {flange} vs isc-kin fk {fk[:3]}"
    assert len(pose["camera_arm"]) == 9 and len(pose["shapes"]) == len(get("/api/scene")["shapes"])
print("frame and pose: the nearest rows, isc-kin's FK")
events = get("/api/events")
assert all("t" in e and "kind" in e for e in events), events
kinds = [e["kind"] for e in events]
assert "vision_stale" in kinds and kinds[-1] == "end", kinds
assert [e["t"] for e in events] == sorted(e["t"] for e in events), "events are not in time order"
stale = next(e for e in events if e["kind"] == "vision_stale")
assert 2.0 <= stale["t"] <= 2.2 and stale["category"] == "fault", stale
print("events:", kinds)
pose = get("/api/pose?t=2.5")
assert pose["trajectory"] and len(pose["trajectory"]["control_points"]) == get("/api/scene")["control_points"]
# The run has the img_* columns (issue #17): the image plane is the tracker's, not a projection.
assert pose["image"]["source"] == "telemetry" and pose["object_source"] == "scene", pose["image"]
newest = get("/api/frame")
assert newest["t"] == times[-1], "no t: the newest row"
series = get("/api/series?columns=q_1,tank,nope&from=1&to=2&max=5")
assert set(series) == {"t", "q_1", "tank"} and len(series["t"]) <= 5 and all(1 <= t <= 2 for t in series["t"]), series
for bad in ("/api/frame?t=abc", "/api/pose?t=", "/api/frame?t=nan"):
    try:
        urllib.request.urlopen(url + bad, timeout=10)
        raise AssertionError(bad + " was answered")
    except urllib.error.HTTPError as e:
        assert e.code == 400, (bad, e.code)
page = urllib.request.urlopen(url + "/", timeout=10).read().decode()
assert "/vendor/three.module.min.js" in page and "://" not in page.replace("http://www.w3.org", ""), "the page loads something from elsewhere"
three = urllib.request.urlopen(url + "/vendor/three.module.min.js", timeout=10)
assert three.headers["Content-Type"].startswith("text/javascript") and len(three.read()) > 100000
for js in ("/js/main.js", "/vendor/addons/controls/OrbitControls.js"):
    assert urllib.request.urlopen(url + js, timeout=10).status == 200
try:
    urllib.request.urlopen(url + "/api/live", timeout=10)
    raise AssertionError("a replay has no live stream")
except urllib.error.HTTPError as e:
    assert e.code == 404, e.code
print("queries, page and vendored three.js: ok")
PY

# The same port again: exit 1, the reason named.
port="${view_url##*:}"
set +e
msg=$(timeout 10 "$view" --replay "$work/run" --port "$port" 2>&1)
rc=$?
set -e
[[ $rc -eq 1 ]] || fail "a port in use exited $rc: $msg"
grep -q "cannot listen on 127.0.0.1:$port: Address already in use" <<<"$msg" || fail "no reason: $msg"
stop_view || fail "SIGTERM did not stop isc-view with 0"
echo "ok   port in use: $msg"
echo "ok   SIGTERM: exit 0"

# A folder without telemetry, and a malformed one: exit 1 naming the file.
mkdir "$work/empty"
set +e
msg=$(timeout 10 "$view" --replay "$work/empty" --port 0 2>&1); rc=$?
set -e
[[ $rc -eq 1 ]] && grep -q "$work/empty: no telemetry.csv" <<<"$msg" || fail "empty folder: exit $rc, $msg"
mkdir "$work/bad" && printf 't,u\n0,1\n0.1,oops\n' > "$work/bad/telemetry.csv"
set +e
msg=$(timeout 10 "$view" --replay "$work/bad" --port 0 2>&1); rc=$?
set -e
[[ $rc -eq 1 ]] && grep -q "telemetry.csv:3: column u is not a number" <<<"$msg" || fail "bad folder: exit $rc, $msg"
echo "ok   unreadable folders: exit 1 with the file named"

# A black box alone (a safety stop's folder) is a run too.
mkdir "$work/box" && cp "$work/run/telemetry.csv" "$work/box/blackbox-1234.csv"
start_view "$work/box.log" --replay "$work/box"
python3 -c "import json,sys,urllib.request as u; s=json.load(u.urlopen(sys.argv[1]+'/api/status')); assert s['telemetry'].endswith('blackbox-1234.csv'), s" "$view_url"
stop_view
echo "ok   a black box alone is replayed"

# Bad arguments: 2.
for args in "" "--live --replay $work/run" "--replay $work/run --ring /x" "--replay $work/run --port 70000"; do
  set +e
  # shellcheck disable=SC2086
  timeout 10 "$view" $args >/dev/null 2>&1; rc=$?
  set -e
  [[ $rc -eq 2 ]] || fail "'isc-view $args' exited $rc, not 2"
done
echo "ok   bad arguments: exit 2"
echo "isc-view API: ok"

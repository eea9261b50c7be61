#!/usr/bin/env bash
# isc-audit's gate (docs/timing.md): its exit code is 1 exactly when an audited goal (0 heap
# allocations, 0 page faults, 0 deadline misses) failed in its own report, 0 otherwise;
# --no-gate reports the same and exits 0.
#  1. Runs whose misses depend on this shared machine: the exit code must agree with the
#     report either way.
#  2. A run that misses for certain: a real-time run stopped (SIGSTOP) for 100 ms, a hundred
#     periods with no tick, must exit 1 and name the missed periods; the same with --no-gate
#     exits 0.
#   isc_audit_gate_test.sh ISC_AUDIT
set -euo pipefail
audit="$1"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
misses() { python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["deadline_misses"])' "$1"; }
missed() { python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["missed_periods"])' "$1"; }
for args in "--ticks 3000" "--ticks 3000 --worst-case --period-us 100"; do
  set +e
  # shellcheck disable=SC2086
  "$audit" $args --json >"$work/report.json" 2>"$work/err"
  rc=$?
  set -e
  verdict=$(python3 -c '
import json, sys
r = json.load(open(sys.argv[1]))
failed = r["heap_allocations"] > 0 or r["page_faults"] > 0 or r["deadline_misses"] > 0 or (r["missed_periods"] or 0) > 0
assert r["gate"]["passed"] == (not failed), r["gate"]
assert r["wakeup_latency_us"] is None and r["missed_periods"] is None, "fast mode has no schedule: " + repr(r)
print(1 if failed else 0)' "$work/report.json") || fail "report is not valid JSON or its gate disagrees: $(head -c 400 "$work/report.json")"
  [[ $rc -eq $verdict ]] || fail "isc-audit $args exited $rc, its report says $verdict"
  [[ $rc -eq 0 ]] || grep -q "audited goal" "$work/err" || fail "a failed gate is not explained: $(cat "$work/err")"
  # shellcheck disable=SC2086
  "$audit" $args --no-gate >/dev/null 2>&1 || fail "--no-gate exited non-zero"
  echo "ok   isc-audit $args: exit $rc (deadline misses: $(misses "$work/report.json"), missed periods: $(missed "$work/report.json"))"
done

# 2. 2 s in real time; stopped for 100 ms after 0.8 s (the 200 start-up ticks come first).
stalled() {  # stalled OUT ERR [ARGS...]: run, stop 100 ms in, return the exit code
  local out="$1" err="$2"
  shift 2
  "$audit" --realtime --ticks 2000 --json "$@" >"$out" 2>"$err" &
  local pid=$!
  sleep 0.8
  kill -STOP "$pid"
  sleep 0.1
  kill -CONT "$pid"
  set +e
  wait "$pid"
  local rc=$?
  set -e
  return $rc
}
rc=0
stalled "$work/stall.json" "$work/stall.err" || rc=$?
[[ $rc -eq 1 ]] || fail "a real-time run stopped for 100 ms exited $rc, not 1: $(cat "$work/stall.err")"
# 100 ms at 1 kHz: about 100 periods without a tick (at least 50 however the signals land).
[[ $(missed "$work/stall.json") -ge 50 ]] || fail "the stopped run reports $(missed "$work/stall.json") missed periods"
grep -q "audited goals\? failed: .*missed periods" "$work/stall.err" || fail "the missed periods are not named: $(cat "$work/stall.err")"
echo "ok   a real-time run stopped for 100 ms: exit 1, $(missed "$work/stall.json") missed periods, named on stderr"
rc=0
stalled "$work/nogate.json" "$work/nogate.err" --no-gate || rc=$?
[[ $rc -eq 0 ]] || fail "the same with --no-gate exited $rc: $(cat "$work/nogate.err")"
[[ $(missed "$work/nogate.json") -ge 50 ]] || fail "the stopped --no-gate run reports $(missed "$work/nogate.json") missed periods"
grep -q "reported only" "$work/nogate.err" || fail "--no-gate does not say the failure was only reported"
echo "ok   the same with --no-gate: exit 0, $(missed "$work/nogate.json") missed periods reported"

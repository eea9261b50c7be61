#!/usr/bin/env bash
# isc-audit's gate: its exit code is 1 exactly when an audited goal (0 heap allocations, 0
# page faults, 0 deadline misses) failed in its own report, 0 otherwise; --no-gate reports
# the same and exits 0. Whether this machine misses a deadline is not asserted (it is
# shared and noisy): the 100 us period makes misses likely, and either way the exit code
# must agree with the report.
#   isc_audit_gate_test.sh ISC_AUDIT
set -euo pipefail
audit="$1"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
for args in "--ticks 3000" "--ticks 3000 --worst-case --period-us 100"; do
  set +e
  # shellcheck disable=SC2086
  "$audit" $args --json >"$work/report.json" 2>"$work/err"
  rc=$?
  set -e
  verdict=$(python3 -c '
import json, sys
r = json.load(open(sys.argv[1]))
failed = r["heap_allocations"] > 0 or r["page_faults"] > 0 or r["deadline_misses"] > 0
assert r["gate"]["passed"] == (not failed), r["gate"]
print(1 if failed else 0)' "$work/report.json") || fail "report is not valid JSON or its gate disagrees: $(head -c 400 "$work/report.json")"
  [[ $rc -eq $verdict ]] || fail "isc-audit $args exited $rc, its report says $verdict"
  [[ $rc -eq 0 ]] || grep -q "audited goal" "$work/err" || fail "a failed gate is not explained: $(cat "$work/err")"
  # shellcheck disable=SC2086
  "$audit" $args --no-gate >/dev/null 2>&1 || fail "--no-gate exited non-zero"
  echo "ok   isc-audit $args: exit $rc (deadline misses: $(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["deadline_misses"])' "$work/report.json"))"
done

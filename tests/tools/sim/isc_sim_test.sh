#!/usr/bin/env bash
# isc-sim's contract: two runs of the same scenario give byte-identical outputs; a bad
# scenario exits non-zero naming the key.
set -euo pipefail
sim="$1"
here="$(cd "$(dirname "$0")" && pwd)"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
"$sim" --scenario "$here/short.toml" --out "$out/a" --every 1 --no-plots
"$sim" --scenario "$here/short.toml" --out "$out/b" --every 1 --no-plots
for f in telemetry.csv summary.json scene.json plan_costs.csv; do
  cmp "$out/a/$f" "$out/b/$f" || { echo "FAIL: $f differs between two runs"; exit 1; }
done
lines=$(wc -l < "$out/a/telemetry.csv")
[[ $lines -eq 3001 ]] || { echo "FAIL: expected 3001 telemetry lines, got $lines"; exit 1; }
grep -q '"kind": "vision_stale"' "$out/a/summary.json" || { echo "FAIL: the injected dropout is not in the summary"; exit 1; }
set +e
msg=$("$sim" --scenario "$here/bad_key.toml" --out "$out/c" --no-plots 2>&1)
rc=$?
set -e
[[ $rc -eq 2 ]] || { echo "FAIL: bad scenario exit code $rc"; exit 1; }
grep -q 'hand\[0\].lambda: missing required key' <<<"$msg" || { echo "FAIL: message does not name the key: $msg"; exit 1; }
echo "isc-sim contract: ok"

#!/usr/bin/env bash
# isc-firmware writes telemetry to its shared-memory ring while isc-record drains it to
# CSV; the recorder ends by itself when the firmware stops.
set -euo pipefail
firmware="$1"
record="$2"
config_src="$3"
dir="$(mktemp -d)"
name="/isc-test-record-$$"
trap 'rm -rf "$dir"; rm -f "/dev/shm/${name#/}"' EXIT
sed "s|^shm_name = .*|shm_name = \"$name\"|" "$config_src" > "$dir/cell.toml"
"$firmware" --config "$dir/cell.toml" --duration 2 > "$dir/firmware.log" 2>&1 &
fw=$!
for _ in $(seq 50); do [[ -e "/dev/shm/${name#/}" ]] && break; sleep 0.02; done
"$record" --name "$name" --out "$dir/telemetry.csv" --every 10
wait "$fw"
lines=$(wc -l < "$dir/telemetry.csv")
head -1 "$dir/telemetry.csv" | grep -q '^t,u,lambda_1,' || { echo "FAIL: no header"; exit 1; }
# 2 s at 1 kHz, every 10th tick: ~200 rows (minus what was written before the recorder attached).
(( lines > 100 && lines <= 202 )) || { echo "FAIL: $lines lines"; cat "$dir/firmware.log"; exit 1; }
grep -q "2000 ticks" "$dir/firmware.log" || { echo "FAIL: firmware statistics line missing"; cat "$dir/firmware.log"; exit 1; }
echo "isc-record drained $((lines - 1)) rows"

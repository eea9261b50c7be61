#!/usr/bin/env bash
# isc-firmware writes telemetry to its shared-memory ring while isc-record drains it to
# CSV; the recorder ends by itself when the firmware stops. A write that fails (a full
# disk for the CSV, a file-size limit for the black box) is reported by file and reason,
# and the exit code says so.
set -euo pipefail
firmware="$1"
record="$2"
config_src="$3"
dir="$(mktemp -d)"
name="/isc-test-record-$$"
trap 'rm -rf "$dir"; rm -f "/dev/shm/${name#/}"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
# Its own ring; the stall bound raised: a loaded test machine must not turn these checks into stall stops.
sed -e "s|^shm_name = .*|shm_name = \"$name\"|" -e "s|^stall_limit_ms = .*|stall_limit_ms = 1000|" -e "s|^deadline_miss_limit = .*|deadline_miss_limit = 1000|" "$config_src" > "$dir/cell.toml"
# Up to 10 s: a loaded machine can take seconds to start the firmware.
wait_for_ring() {
  for _ in $(seq 500); do [[ -e "/dev/shm/${name#/}" ]] && return 0; sleep 0.02; done
  cat "$dir/firmware.log"; fail "the firmware did not create its ring within 10 s"
}

"$firmware" --config "$dir/cell.toml" --duration 2 > "$dir/firmware.log" 2>&1 &
fw=$!
wait_for_ring
"$record" --name "$name" --out "$dir/telemetry.csv" --every 10 --owner "$(id -un)"
wait "$fw"
lines=$(wc -l < "$dir/telemetry.csv")
head -1 "$dir/telemetry.csv" | grep -q '^t,u,lambda_1,' || fail "no header"
# 2 s at 1 kHz, every 10th tick: ~200 rows (minus what was written before the recorder attached).
(( lines > 100 && lines <= 202 )) || { cat "$dir/firmware.log"; fail "$lines lines"; }
grep -Eq "20[0-9][0-9] ticks" "$dir/firmware.log" || { cat "$dir/firmware.log"; fail "firmware statistics line missing"; }
echo "isc-record drained $((lines - 1)) rows"

# A ring owned by another user than the one it must be (--owner: the firmware's) is refused
# (fstat of the mapped descriptor): a ring pre-created by anyone else is never recorded.
other=65534; [[ $(id -u) -eq $other ]] && other=0
"$firmware" --config "$dir/cell.toml" --duration 3 > "$dir/firmware.log" 2>&1 &
fw=$!
wait_for_ring
set +e
"$record" --name "$name" --out "$dir/other.csv" --owner "$other" 2> "$dir/record.err"
rc=$?
"$record" --name "$name" --out "$dir/other.csv" --owner no-such-user-isc 2> "$dir/usage.err"
rc_usage=$?
set -e
wait "$fw" || true
[[ $rc -eq 1 ]] || fail "a ring of another owner: exit $rc, $(cat "$dir/record.err")"
grep -q "owned by uid $(id -u), not the expected $other" "$dir/record.err" || fail "$(cat "$dir/record.err")"
[[ ! -s "$dir/other.csv" ]] || fail "a ring of another owner was recorded"
[[ $rc_usage -eq 2 ]] && grep -q "no such user" "$dir/usage.err" || fail "--owner of no user: exit $rc_usage, $(cat "$dir/usage.err")"
echo "ok   a ring of another owner is refused: $(tail -1 "$dir/record.err")"

# A full disk under the CSV: named, exit 1 (it was 1 without a word before).
"$firmware" --config "$dir/cell.toml" --duration 1 > "$dir/firmware.log" 2>&1 &
fw=$!
wait_for_ring
set +e
"$record" --name "$name" --out /dev/full 2> "$dir/record.err"
rc=$?
set -e
wait "$fw" || true
[[ $rc -eq 1 ]] || fail "writing to /dev/full exited $rc"
grep -q "/dev/full: write failed: No space left on device" "$dir/record.err" || fail "$(cat "$dir/record.err")"
echo "ok   a full disk is reported: $(head -1 "$dir/record.err")"

# A black box that cannot be written whole (a file-size limit, SIGXFSZ ignored so the write
# fails with EFBIG): reported, exit 1, although the CSV (/dev/null, not limited) was fine.
# The firmware's camera at 1 Hz makes it stop on vision loss within the first second.
sed "s|^vision_rate_hz = .*|vision_rate_hz = 1.0|" "$dir/cell.toml" > "$dir/stop.toml"
mkdir "$dir/box"
"$firmware" --config "$dir/stop.toml" --duration 2 > "$dir/firmware.log" 2>&1 &
fw=$!
wait_for_ring
set +e
( trap '' XFSZ; ulimit -f 16; exec "$record" --name "$name" --out /dev/null --blackbox "$dir/box" ) 2> "$dir/record.err"
rc=$?
set -e
wait "$fw" || true
[[ $rc -eq 1 ]] || fail "an incomplete black box exited $rc: $(cat "$dir/record.err")"
grep -q "black box incomplete: $dir/box/blackbox-[0-9]*.csv: write failed: File too large" "$dir/record.err" ||
  fail "$(cat "$dir/record.err")"
echo "ok   an incomplete black box is reported: $(grep incomplete "$dir/record.err")"

# A restart appends to a recording with the same columns, and moves one with other columns
# (another version) aside; nothing recorded is truncated.
before=$(wc -l < "$dir/telemetry.csv")
"$firmware" --config "$dir/cell.toml" --duration 1 > "$dir/firmware.log" 2>&1 &
fw=$!
wait_for_ring
"$record" --name "$name" --out "$dir/telemetry.csv" --every 10
wait "$fw"
after=$(wc -l < "$dir/telemetry.csv")
(( after > before + 50 )) || fail "a restart did not append ($before -> $after lines)"
[[ $(grep -c '^t,u,lambda_1,' "$dir/telemetry.csv") -eq 1 ]] || fail "the header was written twice"
echo "ok   a restart appends ($before -> $after lines, one header)"
printf 'old,columns\n1,2\n' > "$dir/old.csv"
"$firmware" --config "$dir/cell.toml" --duration 0.5 > "$dir/firmware.log" 2>&1 &
fw=$!
wait_for_ring
"$record" --name "$name" --out "$dir/old.csv" --every 10 2> "$dir/record.err"
wait "$fw"
aside=$(ls "$dir"/old.csv.* 2>/dev/null | head -1)
[[ -n $aside && $(head -1 "$aside") == "old,columns" ]] || fail "the old recording was not moved aside: $(cat "$dir/record.err")"
head -1 "$dir/old.csv" | grep -q '^t,u,lambda_1,' || fail "no new recording"
echo "ok   other columns are moved aside to $(basename "$aside")"

# The black-box directory is checked before anything is recorded.
set +e
"$record" --name "$name" --out "$dir/x.csv" --blackbox "$dir/no-such-dir" 2> "$dir/record.err"
rc=$?
set -e
[[ $rc -eq 1 ]] && grep -q "black-box directory $dir/no-such-dir: No such file or directory" "$dir/record.err" ||
  fail "a missing black-box directory: exit $rc, $(cat "$dir/record.err")"
echo "ok   a missing black-box directory is refused at start-up"

# The ring truncated under the recorder: no SIGBUS, reported, exit 1.
"$firmware" --config "$dir/cell.toml" --duration 3 > "$dir/firmware.log" 2>&1 &
fw=$!
wait_for_ring
"$record" --name "$name" --out "$dir/trunc.csv" 2> "$dir/record.err" &
rec=$!
sleep 0.5
truncate -s 0 "/dev/shm/${name#/}"
set +e
wait "$rec"
rc=$?
set -e
wait "$fw" || true
[[ $rc -eq 1 ]] || fail "the recorder exited $rc after the ring was truncated: $(cat "$dir/record.err")"
grep -q "truncated or re-created under the recorder" "$dir/record.err" || fail "$(cat "$dir/record.err")"
(( $(wc -l < "$dir/trunc.csv") > 100 )) || fail "what was drained before the truncation is lost"
echo "ok   a truncated ring is survived and reported"

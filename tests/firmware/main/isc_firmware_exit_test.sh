#!/usr/bin/env bash
# isc-firmware's exit codes (its --help): 0 after a clean run; 3 when the run ended in a
# latched safety stop, naming the cause; 1 when the configuration cannot be used (a
# directory, an empty file), naming the path.
#   isc_firmware_exit_test.sh ISC_FIRMWARE SIM_TOML
set -euo pipefail
firmware="$1"
sim_toml="$2"
work="$(mktemp -d)"
name="/isc-test-exit-$$"
trap 'rm -rf "$work"; rm -f "/dev/shm/${name#/}"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
run() {  # expected-rc args...
  local expected="$1"
  shift
  set +e
  "$firmware" "$@" >"$work/out" 2>"$work/err"
  local rc=$?
  set -e
  [[ $rc -eq $expected ]] || { cat "$work/out" "$work/err"; fail "isc-firmware $* exited $rc, expected $expected"; }
}

# Its own ring; the stall bound raised: a loaded test machine must not turn these checks into stall stops.
sed -e "s|^shm_name = .*|shm_name = \"$name\"|" -e "s|^stall_limit_ms = .*|stall_limit_ms = 1000|" -e "s|^deadline_miss_limit = .*|deadline_miss_limit = 1000|" "$sim_toml" >"$work/ok.toml"
run 0 --config "$work/ok.toml" --duration 0.5
grep -q "^isc-firmware: isc [0-9.]*, commit .*sha256 [0-9a-f]\{64\}" "$work/out" || fail "no provenance line: $(cat "$work/out")"

# The camera at 1 Hz: more than vision_stop_ms (500) without a pose is a latched vision loss.
sed "s|^vision_rate_hz = .*|vision_rate_hz = 1.0|" "$work/ok.toml" >"$work/slow_vision.toml"
run 3 --config "$work/slow_vision.toml" --duration 2
grep -q "latched safety stop: vision_lost" "$work/err" || fail "cause not named: $(cat "$work/err")"

mkdir "$work/adir"
run 1 --config "$work/adir"
grep -q "is a directory" "$work/err" || fail "$(cat "$work/err")"
printf '# nothing but a comment\n\n' >"$work/empty.toml"
run 1 --config "$work/empty.toml"
grep -q "empty.toml.*is empty" "$work/err" || fail "$(cat "$work/err")"
run 1 --config /dev/zero
grep -q "a device" "$work/err" || fail "$(cat "$work/err")"
echo "isc-firmware exit codes: ok"

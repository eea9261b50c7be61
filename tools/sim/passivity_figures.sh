#!/usr/bin/env bash
# Issue #20's measurements and figures (docs/haptics.md): experiment 2 with the haptic link
# late and lossy, the coupling at the device and, for comparison, in the firmware.
#   tools/sim/passivity_figures.sh [ISC_SIM] [WORK_DIR]
# Runs isc-sim (--every 1) on config/scenarios/experiment2.toml plus one link condition each,
# prints the table of W against its bound, and writes docs/img/passivity_*.png (matplotlib).
set -euo pipefail
if [[ ${1:-} == -h || ${1:-} == --help ]]; then
  sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "$0"
  exit 0
fi
here="$(cd "$(dirname "$0")/../.." && pwd)"
sim="${1:-$here/build/release/tools/isc-sim}"
work="${2:-$(mktemp -d)}"
mkdir -p "$work"
scenarios="$here/config/scenarios"
# The coupling in the firmware, its round-trip bound lifted so that the delay is not cut off
# (allowed in simulation only): issue #20's set-up.
sed -e 's/^coupling = "device"/coupling = "firmware"/' -e 's/^max_haptic_round_trip_ms = [0-9]*/max_haptic_round_trip_ms = 1000/' \
  "$here/config/sim.toml" > "$work/system_firmware.toml"
sed -e 's/^coupling = "device"/coupling = "firmware"/' -e 's/^max_haptic_round_trip_ms = [0-9]*/max_haptic_round_trip_ms = 20/' \
  "$here/config/sim.toml" > "$work/system_firmware20.toml"

run() {  # run NAME SYSTEM FAULT_TOML
  local name="$1" system="$2" faults="$3"
  sed "s|^system = .*|system = \"$system\"|" "$scenarios/experiment2.toml" > "$work/$name.toml"
  printf '%b' "$faults" >> "$work/$name.toml"
  "$sim" --scenario "$work/$name.toml" --out "$work/$name" --every 1 --no-plots > "$work/$name.log"
}
delay() { printf '\n[[fault]]\nat_s = %s\nduration_s = %s\nkind = "haptic_delay"\n%s\nseed = 5\n' "$1" "$2" "$3"; }
loss() { printf '\n[[fault]]\nat_s = 2.0\nduration_s = 100.0\nkind = "haptic_loss"\nloss = 0.5\nseed = 5\n'; }
dev="$here/config/sim.toml"
run none "$dev" ""
for d in 50 100 124; do run "d$d" "$dev" "$(delay 2.0 100.0 "delay_ms = $d.0")"; done
run l50 "$dev" "$(loss)"
for d in 50 100 110; do run "d${d}_l50" "$dev" "$(delay 2.0 100.0 "delay_ms = $d.0")$(loss)"; done
run dev_up80 "$dev" "$(delay 5.0 40.0 $'delay_up_ms = 80.0\ndelay_down_ms = 0.0')"
run dev_d40 "$dev" "$(delay 5.0 40.0 "delay_ms = 40.0")"
run dev_d75 "$dev" "$(delay 25.0 12.0 "delay_ms = 75.0")"
run fw_none "$work/system_firmware.toml" ""
run fw_up80 "$work/system_firmware.toml" "$(delay 5.0 40.0 $'delay_up_ms = 80.0\ndelay_down_ms = 0.0')"
run fw_d40 "$work/system_firmware.toml" "$(delay 5.0 40.0 "delay_ms = 40.0")"
run fw_d75 "$work/system_firmware.toml" "$(delay 25.0 12.0 "delay_ms = 75.0")"
run fw20_d9 "$work/system_firmware20.toml" "$(delay 2.0 100.0 "delay_ms = 9.0")"
run fw20_d40 "$work/system_firmware20.toml" "$(delay 5.0 40.0 "delay_ms = 40.0")"
cmp -s "$work/none/telemetry.csv" "$work/fw_none/telemetry.csv" && echo "no delay: telemetry.csv byte-identical with the coupling at the device and in the firmware"

PYTHONPATH="$here/tests/tools/sim" python3 - "$work" <<'PY'
import json, os, sys
import check_run as c
K, B, E0 = [150.0, 150.0, 150.0, 1.5], [5.0, 5.0, 5.0, 0.05], 0.05
work = sys.argv[1]
print("| run | coupling | max round trip (ms) | datagrams lost (down/up) | W at the end (J) | max W_k (J) | max (W_k − E(0) − Z_k) (J) | faults |")
print("|---|---|---|---|---|---|---|---|")
for name in ["none", "d50", "d100", "d124", "l50", "d50_l50", "d100_l50", "d110_l50", "dev_up80", "dev_d40", "dev_d75",
             "fw_none", "fw_up80", "fw_d40", "fw_d75", "fw20_d9", "fw20_d40"]:
    out = os.path.join(work, name)
    s = json.load(open(os.path.join(out, "summary.json")))
    d = c.read_device(out)
    worst, _, _, _ = c.zoh_bound_check([d[f"y_{i+1}"] for i in range(4)], [d[f"tau_{i+1}"] for i in range(4)], K, B, 1e-3, E0)
    kinds = ", ".join(sorted({f["kind"] for f in s["faults"]})) or "—"
    print(f"| {name} | {s['haptic_coupling']} | {s['max_haptic_round_trip_ms']:.0f} | {s['haptic_commands_dropped']}/{s['haptic_states_dropped']} "
          f"| {s['energy_to_operator_J']:+.3f} | {max(d['W']):.3f} | **{worst:+.4f}** | {kinds} |")
PY
plot=(/usr/bin/python3 "$here/tools/sim/plot_passivity.py")
"${plot[@]}" "$here/docs/img/passivity_experiment2.png" "no delay=$work/none" "50 ms each way=$work/d50" \
  "100 ms each way=$work/d100" "124 ms each way (largest tolerated)=$work/d124"
"${plot[@]}" "$here/docs/img/passivity_experiment2_loss.png" "no delay, 50 % loss=$work/l50" "50 ms, 50 % loss=$work/d50_l50" \
  "100 ms, 50 % loss=$work/d100_l50" "110 ms, 50 % loss (largest tolerated)=$work/d110_l50"
"${plot[@]}" "$here/docs/img/passivity_experiment2_firmware_coupling.png" \
  "coupling in the firmware, 40 ms each way (issue #20)=$work/fw_d40" "coupling in the firmware, 9 ms each way (round trip 19 ms)=$work/fw20_d9"

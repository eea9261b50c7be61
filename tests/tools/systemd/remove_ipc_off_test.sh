#!/usr/bin/env bash
# A unit keeps RemoveIPC off (docs/deploy.md, "Shared memory"): with it on, systemd removes
# every POSIX segment owned by the unit's user or group when the unit stops, and the
# firmware's and the recorder's groups own segments other processes still use (the tracker's
# /isc_vision, the telemetry ring). The unit's last RemoveIPC= assignment is the one in force;
# it must be written, and "no".
#   remove_ipc_off_test.sh UNIT_FILE
set -euo pipefail
unit=$1
last=$(grep -E '^[[:space:]]*RemoveIPC[[:space:]]*=' "$unit" | tail -n 1 | sed -E 's/^[^=]*=[[:space:]]*//; s/[[:space:]]+$//') || true
case "${last,,}" in
  no|false|off|0) echo "$unit: RemoveIPC=$last"; exit 0 ;;
  "") echo "FAIL: $unit: no RemoveIPC= line (write RemoveIPC=no, and why)"; exit 1 ;;
  *) echo "FAIL: $unit: RemoveIPC=$last would remove shared memory other processes still use"; exit 1 ;;
esac

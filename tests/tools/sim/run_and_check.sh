#!/usr/bin/env bash
# Runs isc-sim on SCENARIO at full rate (--every 1, no plots) and checks the run with
# check_run.py (the checks are listed there):  run_and_check.sh ISC_SIM SCENARIO CHECK...
set -euo pipefail
sim="$1"
scenario="$2"
shift 2
here="$(cd "$(dirname "$0")" && pwd)"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
"$sim" --scenario "$scenario" --out "$out" --every 1 --no-plots
python3 "$here/check_run.py" "$out" "$scenario" "$@"

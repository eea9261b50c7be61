#!/usr/bin/env bash
# Runs a scenario with more [[fault]] windows: SCENARIO's text (its `system` path made
# absolute) followed by FAULTS (a file of [[fault]] tables, or another table such as
# [vision]; @SCENARIO_DIR@ in it is SCENARIO's folder), through run_and_check.sh:
#   run_with_faults.sh ISC_SIM SCENARIO FAULTS CHECK...
set -euo pipefail
sim="$1"
scenario="$2"
faults="$3"
shift 3
here="$(cd "$(dirname "$0")" && pwd)"
dir="$(mktemp -d)"
trap 'rm -rf "$dir"' EXIT
python3 - "$scenario" "$faults" "$dir/scenario.toml" <<'PY'
import os, re, sys
base, faults, out = sys.argv[1:]
text = open(base).read()
m = re.search(r'^system\s*=\s*"([^"]*)"', text, re.M)
if m and not m.group(1).startswith("/"):
    path = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(base)), m.group(1)))
    text = text[:m.start(1)] + path + text[m.end(1):]
extra = open(faults).read().replace("@SCENARIO_DIR@", os.path.dirname(os.path.abspath(base)))
open(out, "w").write(text.rstrip("\n") + "\n\n" + extra)
PY
bash "$here/run_and_check.sh" "$sim" "$dir/scenario.toml" "$@"

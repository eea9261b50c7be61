#!/usr/bin/env bash
# An installed isc-sim starts the plot script installed beside it (PREFIX/share/isc/), not
# the source tree's: install into a temporary prefix, put a stand-in script there that
# leaves a mark, run the installed isc-sim, and look for the mark.
#   installed_plot_script_test.sh BUILD_DIR SCENARIO
set -euo pipefail
build="$1"
scenario="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
cmake --install "$build" --prefix "$work/prefix" >/dev/null
[[ -x $work/prefix/bin/isc-sim && -f $work/prefix/share/isc/plot_run.py ]] || fail "isc-sim or plot_run.py not installed"
cat >"$work/prefix/share/isc/plot_run.py" <<'PY'
import os, sys
open(os.path.join(sys.argv[1], "installed-script-ran"), "w").write(" ".join(sys.argv[1:]))
PY
"$work/prefix/bin/isc-sim" --scenario "$scenario" --out "$work/run" --every 100 || fail "installed isc-sim failed"
[[ -f $work/run/installed-script-ran ]] || fail "the installed plot script was not the one started"
echo "installed isc-sim uses PREFIX/share/isc/plot_run.py: ok"

#!/usr/bin/env bash
# An installed isc-sim starts the plot script installed beside it (PREFIX/share/isc/), not
# the source tree's: install into a temporary prefix, put a stand-in script there that
# leaves a mark, run the installed isc-sim, and look for the mark. Then a plot script that
# fails: isc-sim must exit 1 and say so (the data files still written), and 0 with --no-plots.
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

printf 'import sys\nsys.exit(3)\n' >"$work/prefix/share/isc/plot_run.py"
set +e
"$work/prefix/bin/isc-sim" --scenario "$scenario" --out "$work/failed" --every 100 2>"$work/failed.err"
rc=$?
set -e
[[ $rc -eq 1 ]] || fail "isc-sim exited $rc when its plot script failed, not 1"
grep -q "plotting failed" "$work/failed.err" || fail "the plotting failure is not named: $(cat "$work/failed.err")"
[[ -s $work/failed/telemetry.csv && -s $work/failed/summary.json ]] || fail "the data files were not written before plotting"
"$work/prefix/bin/isc-sim" --scenario "$scenario" --out "$work/noplots" --every 100 --no-plots \
  || fail "--no-plots exited non-zero beside a failing plot script"
echo "a failing plot script: isc-sim exits 1 and names it; --no-plots exits 0: ok"

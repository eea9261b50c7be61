#!/usr/bin/env bash
# README's main command on a fresh clone: git clone the source into a temporary folder and
# run tools/run-demo there. The programs come from this build tree (ISC_DEMO_BIN), so the
# test takes seconds, but every path, config and scenario is the clone's, and out/ starts
# from nothing: what a new user gets. Skipped (exit 77) when the source is not a git checkout.
#   run_demo_clone_test.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
src="$1"
bin="$2"
git -C "$src" rev-parse HEAD >/dev/null 2>&1 || { echo "not a git checkout: skipped"; exit 77; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
git clone --quiet --no-hardlinks "$src" "$work/clone"
# Uncommitted changes to tracked files (a developer's tree) are what the build tree was built
# from: check them out too. Untracked files stay out, as they would from a real clone.
if snapshot=$(git -C "$src" stash create) && [[ -n $snapshot ]]; then
  git -C "$work/clone" fetch --quiet "$src" "$snapshot"
  git -C "$work/clone" checkout --quiet "$snapshot"
fi
[[ ! -e $work/clone/out ]] || fail "a clone already has out/"
rc=0
ISC_DEMO_BIN="$bin" "$work/clone/tools/run-demo" >"$work/log" 2>&1 || rc=$?
[[ $rc -eq 0 ]] || { tail -30 "$work/log"; fail "run-demo exited $rc"; }
for f in summary.json commands_cues_costs.png scene.png telemetry.csv; do
  [[ -s $work/clone/out/experiment2/$f ]] || { tail -30 "$work/log"; fail "out/experiment2/$f not written"; }
done
python3 -c 'import json,sys; s=json.load(open(sys.argv[1])); assert s["u_final"] > 0.999, s["u_final"]' \
  "$work/clone/out/experiment2/summary.json" || fail "experiment 2 did not reach the final pose"
grep -q "run-demo: \[3/3\]" "$work/log" || fail "no stage lines in the demo's output"
echo "run-demo on a fresh clone: ok"

#!/usr/bin/env bash
# A build for a higher ISA level, started on an older CPU (QEMU's user-mode emulation of a
# Nehalem: x86-64-v2, no AVX), exits 1 with a message naming what the CPU lacks, before any
# code compiled for that level runs: never a SIGILL (exit 132).
#   older_cpu_test.sh QEMU EXECUTABLE LEVEL
set -euo pipefail
qemu="$1"
exe="$2"
level="$3"
log="$(mktemp)"
trap 'rm -f "$log"' EXIT
rc=0
"$qemu" -cpu Nehalem "$exe" --version >/dev/null 2>"$log" || rc=$?
err=$(grep -v '^qemu-x86_64: warning' "$log" || true)
[[ $rc -eq 1 ]] || { echo "FAIL: exit $rc on a Nehalem (132 would be SIGILL): $err"; exit 1; }
grep -q "this build is for the $level instruction-set level, and this CPU lacks avx" <<<"$err" ||
  { echo "FAIL: the message does not name the level and what is missing: $err"; exit 1; }
echo "ok   $(basename "$exe") on a Nehalem: $err"

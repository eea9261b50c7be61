#!/usr/bin/env bash
# Every executable behaves like a Unix tool: --help prints the usage on stdout and exits 0,
# --version prints the isc version and commit and exits 0, a bad argument prints the
# problem and the usage on stderr and exits 2. Every script under tools/ answers --help
# without side effects (no package install, no configure, no build, no output folder).
#   cli_contract_test.sh SOURCE_DIR EXECUTABLE...
set -euo pipefail
src="$1"
shift
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

for exe in "$@"; do
  name="$(basename "$exe")"
  "$exe" --help >"$work/out" 2>"$work/err" || fail "$name --help exited $?"
  [[ -s $work/out ]] || fail "$name --help printed nothing on stdout"
  [[ ! -s $work/err ]] || fail "$name --help wrote to stderr: $(cat "$work/err")"
  grep -qi "exit codes" "$work/out" || fail "$name --help does not document its exit codes"
  "$exe" --version >"$work/out" 2>"$work/err" || fail "$name --version exited $?"
  grep -Eq "^$name \(isc [0-9]+\.[0-9]+\.[0-9]+, commit ([0-9a-f]{40}(-dirty)?|unknown)(, for [a-z0-9-]+)?\)$" "$work/out" ||
    fail "$name --version printed '$(cat "$work/out")'"
  set +e
  "$exe" --no-such-option >"$work/out" 2>"$work/err"
  rc=$?
  set -e
  [[ $rc -eq 2 ]] || fail "$name with a bad argument exited $rc, not 2"
  [[ ! -s $work/out ]] || fail "$name with a bad argument wrote to stdout"
  # The bad option is named, or (CLI11 checks them first) the missing required one.
  grep -Eq -- "--no-such-option|is required" "$work/err" || fail "$name does not name the problem: $(cat "$work/err")"
  grep -qi "usage" "$work/err" || fail "$name prints no usage with a bad argument"
  echo "ok   $name"
done

# Scripts: stubs in front of PATH record any attempt to install, configure or build.
mkdir -p "$work/stubs"
for tool in apt-get cmake ctest make cyclictest python3 clang++; do
  printf '#!/bin/sh\necho "%s $*" >> "%s/side-effects"\nexit 0\n' "$tool" "$work" >"$work/stubs/$tool"
  chmod +x "$work/stubs/$tool"
done
for script in "$src"/tools/*; do
  [[ -f $script && -x $script && $(head -c 2 "$script") == "#!" ]] || continue
  name="$(basename "$script")"
  before="$(ls -A "$src")"
  PATH="$work/stubs:$PATH" "$script" --help >"$work/out" 2>"$work/err" || fail "$name --help exited $?"
  [[ -s $work/out ]] || fail "$name --help printed nothing"
  [[ ! -e $work/side-effects ]] || fail "$name --help ran: $(cat "$work/side-effects")"
  [[ $before == "$(ls -A "$src")" ]] || fail "$name --help created something in the source tree"
  echo "ok   $name (script)"
done
# The scripts in tools/'s folders (plotters, figure makers, helpers): --help exits 0 on stdout
# and does nothing else. Their own interpreter (python3 is a stub above, so it is put back).
real_python="$(PATH="${PATH#"$work/stubs:"}" command -v python3)"
while IFS= read -r script; do
  [[ $(head -c 2 "$script") == "#!" ]] || continue
  name="${script#"$src"/}"
  before="$(ls -A "$(dirname "$script")")"
  rm -f "$work/side-effects"
  case "$script" in
    *.py) PATH="$work/stubs:$PATH" "$real_python" "$script" --help >"$work/out" 2>"$work/err" || fail "$name --help exited $?: $(cat "$work/err")" ;;
    *) PATH="$work/stubs:$PATH" "$script" --help >"$work/out" 2>"$work/err" || fail "$name --help exited $?: $(cat "$work/err")" ;;
  esac
  [[ -s $work/out ]] || fail "$name --help printed nothing"
  [[ ! -e $work/side-effects ]] || fail "$name --help ran: $(cat "$work/side-effects")"
  [[ $before == "$(ls -A "$(dirname "$script")")" ]] || fail "$name --help created something beside it"
  echo "ok   $name (script)"
done < <(find "$src/tools" -mindepth 2 -type f -perm -u+x \( -name '*.py' -o -name '*.sh' \) -not -path '*/node_modules/*' | sort)
echo "command-line contract: ok"

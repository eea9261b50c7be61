#!/usr/bin/env bash
# Sources are listed by hand in their target's CMakeLists.txt (docs/architecture.md,
# "Build"): a file nobody lists is never compiled and its tests never run. Every .cpp and .c
# under the source folders must appear, by its path relative to a CMakeLists.txt in its
# folder or above it (a fuzz harness fuzz_<name>.cpp as isc_fuzz_target(<name> ...)), or as
# ${PROJECT_SOURCE_DIR}/<path> in a cmake/*.cmake module that defines a target.
#   every_source_listed_test.sh SOURCE_DIR
set -euo pipefail
cd "$1"
listed() {
  local file=$1 dir
  grep -qF -- "\${PROJECT_SOURCE_DIR}/$file" cmake/*.cmake && return 0
  dir=$(dirname "$file")
  while [[ $dir != . ]]; do
    if [[ -f $dir/CMakeLists.txt ]]; then
      grep -qF -- "${file#"$dir"/}" "$dir/CMakeLists.txt" && return 0
      if [[ $(basename "$file") =~ ^fuzz_(.*)\.cpp$ ]]; then
        grep -qF -- "isc_fuzz_target(${BASH_REMATCH[1]} " "$dir/CMakeLists.txt" && return 0
      fi
    fi
    dir=$(dirname "$dir")
  done
  return 1
}
missing=0
while IFS= read -r file; do
  listed "$file" || { echo "not listed in any CMakeLists.txt: $file"; missing=1; }
done < <(find control firmware drivers hal tools tests -type f \( -name '*.cpp' -o -name '*.c' \) | sort)
[[ $missing -eq 0 ]] && echo "every source file is listed in its target's CMakeLists.txt"
exit $missing

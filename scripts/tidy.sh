#!/usr/bin/env bash
# clang-tidy (checks and their reasons in .clang-tidy) over the project's own translation
# units, using build/compile_commands.json from `bash scripts/dev.sh build`. Any finding fails.
set -euo pipefail
cd "$(dirname "$0")/.."
[[ -f build/compile_commands.json ]] || { echo "run bash scripts/dev.sh build first" >&2; exit 2; }
mapfile -t files < <(git ls-files 'libs/*/src/*.cpp' 'apps/*.cpp' 'ros/src/*.cpp')
echo "clang-tidy: ${#files[@]} files"
run-clang-tidy -p build -j "$(nproc)" -quiet -warnings-as-errors='*' "${files[@]/#/$PWD/}" 2>&1 \
  | grep -v -E '^[0-9]+ warnings? (and [0-9]+ errors? )?generated\.$|^Suppressed [0-9]+ warnings|^Use -header-filter|^Use -system-headers' \
  | tee build/clang-tidy.log
# run-clang-tidy exits non-zero when any file had a finding (warnings are errors above).
exit "${PIPESTATUS[0]}"

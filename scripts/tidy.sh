#!/usr/bin/env bash
# clang-tidy (checks and their reasons in .clang-tidy) over the project's own translation
# units, using build/compile_commands.json from `bash scripts/dev.sh build`. Any finding fails;
# a unit unchanged since a clean check is not checked again (scripts/tidy-one.sh, its cache).
set -euo pipefail
cd "$(dirname "$0")/.."
[[ -f build/compile_commands.json ]] || { echo "run bash scripts/dev.sh build first" >&2; exit 2; }
# trainer.cpp is left out: clang 14 cannot parse LibTorch 1.13's headers in C++20 mode
# (c10::IValue incomplete in ivalue_inl.h); GCC builds it with every warning as an error.
mapfile -t files < <(git ls-files 'libs/*/src/*.cpp' 'apps/*.cpp' 'ros/src/*.cpp' 'ros2/src/*.cpp' 'examples/*.cpp' | grep -v '^libs/training/src/trainer.cpp$')
echo "clang-tidy: ${#files[@]} files, $(nproc) at a time"
log=build/clang-tidy.log
export INTENTGUIDE_TIDY_CACHE=${INTENTGUIDE_TIDY_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/intentguide/clang-tidy}
: > "$log"
rc=0
printf '%s\n' "${files[@]}" | xargs -P "$(nproc)" -I{} bash scripts/tidy-one.sh {} "$log" \
  || rc=$?
if ((rc != 0)); then
  cat "$log"
  echo "clang-tidy: findings above (also in $log)"
  exit 1
fi
echo "clang-tidy: no finding ($(find "$INTENTGUIDE_TIDY_CACHE" -type f -newer "$log" 2> /dev/null | wc -l) units checked anew, the others unchanged since a clean check: scripts/tidy-one.sh)"

#!/usr/bin/env bash
# clang-tidy on one translation unit (scripts/tidy.sh runs it per file), with a result cache:
# a clean result is remembered under a key made of everything the result depends on: the
# clang-tidy build, .clang-tidy, the installed packages (/var/lib/dpkg/status), the compile
# command, and the unit as the preprocessor sees it (g++ -E -P with that command: every header
# it includes, project and system). The clone's root is replaced by a placeholder first, so a
# fresh clone of the same commit hits. Findings are never cached: a failing unit runs again.
# Hand-written because Debian packages no clang-tidy cache; ccache does not cover clang-tidy.
set -euo pipefail
file=$1 log=$2 root=$PWD
cache=$INTENTGUIDE_TIDY_CACHE  # set by scripts/tidy.sh
# The unit's compile command without its object file (-o X), run from its directory.
read -r dir command < <(python3 -c 'import json, re, sys
for e in json.load(open("build/compile_commands.json")):
    if e["file"] == sys.argv[1]:
        print(e["directory"], re.sub(r" -o \S+", "", e["command"])); break' "$root/$file") || true
[[ -n ${command:-} ]] || { echo "$file: not in build/compile_commands.json" >> "$log"; exit 1; }
pre=$(cd "$dir" && eval "${command/ -c / -E -P -c }" 2> /dev/null | sed "s#$root#@ROOT@#g" | sha256sum) || pre=""
key=$({
  clang-tidy --version
  cat .clang-tidy /var/lib/dpkg/status
  printf '%s\n%s\n' "${command//$root/@ROOT@}" "$pre"
} | sha256sum | cut -c1-40)
if [[ -n $pre && -f $cache/$key ]]; then exit 0; fi
if out=$(clang-tidy -p build --quiet --warnings-as-errors="*" "$file" 2>&1); then
  if [[ -n $pre ]]; then mkdir -p "$cache" && printf '%s\n' "$file" > "$cache/$key"; fi
  exit 0
fi
printf '%s\n' "$out" | grep -v -E "^[0-9]+ (warnings?|errors?)( and [0-9]+ errors?)? generated\.?$" >> "$log"
exit 1

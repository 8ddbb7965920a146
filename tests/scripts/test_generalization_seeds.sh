#!/usr/bin/env bash
# scripts/generalization_seeds.sh: a table row per held-out suite whose fusion cell is the mean
# of the seeds' own reports (their summary.md overview, written by the harness in C++), and an
# existing table kept without --force.
set -euo pipefail
bin=$1 root=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
BIN=$bin bash "$root/scripts/generalization_seeds.sh" --trials 4 "$work/out" 1 2 > "$work/table.md" 2> /dev/null
rows=$(grep -c '^| [a-z0-9]*/\(mixed\|static4\) |' "$work/table.md")
[[ $rows == 14 ]] || { echo "expected 14 suite rows, got $rows"; cat "$work/table.md"; exit 1; }
# fusion is the first method column of each seed's overview table
fusion() { grep "^| $2 |" "$work/out/seed_$1/summary.md" | head -1 | awk -F'|' '{gsub(/[ *]/, "", $3); print $3}'; }
for suite in minjerk/mixed teleop/static4 joystick/mixed; do
  got=$(grep "^| $suite |" "$work/table.md" | awk -F'|' '{gsub(/ /, "", $3); print $3}')
  want=$(awk -v a="$(fusion 1 $suite)" -v b="$(fusion 2 $suite)" 'BEGIN { printf "%.2f", (a + b) / 2 }')
  awk -v g="$got" -v w="$want" 'BEGIN { exit !(g - w < 0.11 && w - g < 0.11) }' ||
    { echo "$suite: fusion $got, the seeds' reports give $want"; exit 1; }
done
before=$(md5sum < "$work/out/seeds.md")
if BIN=$bin bash "$root/scripts/generalization_seeds.sh" --trials 4 "$work/out" 1 > /dev/null 2> "$work/err"; then
  echo "an existing table was overwritten without --force"; exit 1
fi
grep -q "refusing to overwrite" "$work/err" || { cat "$work/err"; exit 1; }
[[ $(md5sum < "$work/out/seeds.md") == "$before" ]] || { echo "seeds.md changed"; exit 1; }
echo "ok: 14 rows, fusion cells match the seeds' reports, existing table kept"

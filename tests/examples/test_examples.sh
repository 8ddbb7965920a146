#!/usr/bin/env bash
# The example programs run and do what they say. Built in-tree here; CI also builds them
# against the installed package (scripts/package.sh).
#   test_examples.sh EXAMPLES_BIN_DIR INTENTGUIDE_CLI
set -euo pipefail
bin=$1
cli=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# quick_start: the README shows it verbatim; at the end of a reach it names the object reached.
readme=$(dirname "$0")/../../README.md
if [[ -f "$readme" ]]; then
  diff <(sed -n '/<!-- examples\/quick_start.cpp -->/,/^```$/p' "$readme" | sed '1,2d;$d') "$(dirname "$0")/../../examples/quick_start.cpp" \
    || { echo "FAIL: README's quick start differs from examples/quick_start.cpp"; exit 1; }
fi

# goal_over_time: at the end of a simulated reach both predictors name the object reached.
"$cli" simulate --scene training --operator expert --trials 3 --seed 3 --out "$work/trials" > /dev/null
for f in "$work"/trials/trial_00[0-2].csv; do
  out=$("$bin/quick_start" "$f")
  tail -1 <<< "$out"
  grep -Eq '^t +[0-9.]+ s  goal ([0-9]+)  p [0-9.]+  \(true \1\)$' <<< "$(tail -1 <<< "$out")" || { echo "FAIL: quick_start on $f"; exit 1; }
  out=$("$bin/goal_over_time" "$f")
  echo "$out" | tail -2
  grep -Eq '^final goal: true ([0-9]+), lstm \1, fusion \1$' <<< "$out" || { echo "FAIL: $f: final goals differ"; exit 1; }
done
# A trial without orientation (columns ee_qx..ee_qw dropped) takes the shipped heading model.
awk -F, 'BEGIN { OFS = "," } /^#/ { print; next } { s = $1 "," $2 "," $3 "," $4; for (i = 9; i <= NF; i++) s = s "," $i; print s }' \
  "$work/trials/trial_000.csv" > "$work/position_only.csv"
out=$("$bin/goal_over_time" "$work/position_only.csv")
grep -q "intent_heading.igm" <<< "$out" || { echo "FAIL: position-only trial did not take the heading model"; exit 1; }
grep -Eq '^final goal: true ([0-9]+), lstm [0-9-]+, fusion \1$' <<< "$out" || { echo "FAIL: position-only: fusion's final goal"; exit 1; }
out=$("$bin/goal_over_time" "$work/trials/trial_000.csv" /nonexistent.igm 2>&1) && { echo "FAIL: a missing model was accepted"; exit 1; }
grep -q "nonexistent.igm" <<< "$out" || { echo "FAIL: the error does not name the model file: $out"; exit 1; }

# custom_predictor: every trial of the session reaches its object (exit status 0 says so).
out=$("$bin/custom_predictor")
echo "$out" | grep -E "^trial|Reached|reached|Timeout|session"
[[ $(grep -c "^  reached after" <<< "$out") -eq 4 ]] || { echo "FAIL: not all 4 trials reached"; exit 1; }

# guidance_loop: a force toward the goal during the reach, zero after the pose stream stops.
out=$("$bin/guidance_loop")
echo "$out"
awk '$1 == "1.000" { if ($3 + 0 <= 0.5) { print "FAIL: no force mid-reach"; exit 1 } }' <<< "$out"
awk '$1 == "2.100" { if ($3 + 0 <= 1.0) { print "FAIL: no force while holding 5 cm from the goal"; exit 1 } }' <<< "$out"
awk '$1 == "2.500" { if ($3 + 0 != 0) { print "FAIL: force after the fault"; exit 1 } }' <<< "$out"
grep -q "^ 2.500 .*fault: off" <<< "$out" || { echo "FAIL: no fault at 2.5 s"; exit 1; }
echo "examples: ok"

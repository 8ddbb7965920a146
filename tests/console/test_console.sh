#!/usr/bin/env bash
# The console in headless Chromium: starts `intentguide console`, runs browser_test.mjs
# (puppeteer-core, installed into BUILD/console-test from tests/console/package-lock.json),
# then `intentguide check` on the trial it recorded. Screenshots: BUILD/console-screenshots.
# usage: test_console.sh INTENTGUIDE BUILD_DIR SOURCE_DIR
set -euo pipefail
cli=$1 build=$2 src=$3
command -v /usr/bin/chromium > /dev/null || { echo "FAILED: /usr/bin/chromium missing (apt-get install chromium)"; exit 1; }
deps=$build/console-test
if [[ ! -f $deps/node_modules/puppeteer-core/package.json || $src/tests/console/package-lock.json -nt $deps/node_modules/.stamp ]]; then
  mkdir -p "$deps"
  cp "$src/tests/console/package.json" "$src/tests/console/package-lock.json" "$deps/"
  # puppeteer-core downloads no browser; Debian's chromium is used.
  (cd "$deps" && npm ci --no-audit --no-fund --loglevel=error) && touch "$deps/node_modules/.stamp"
fi
cp "$src/tests/console/browser_test.mjs" "$deps/"
shots=$build/console-screenshots
records=$(mktemp -d)
log=$(mktemp)
mkdir -p "$shots"
# --input-timeout 5: headless Chromium renders in software on the same two cores as the loop
# and the rest of ctest; a CI run stalled its page past the default 1 s, which released the
# clutch mid-reach (a new prompt, two trial files). The timeout itself: test_engine.cpp.
"$cli" console --port 0 --record "$records" --duration 120 --input-timeout 5 > "$log" 2>&1 &
pid=$!
trap 'kill $pid 2>/dev/null || true; wait $pid 2>/dev/null || true; rm -rf "$records" "$log"' EXIT
for _ in $(seq 100); do grep -q 'http://' "$log" && break; sleep 0.1; done
url=$(grep -o 'http://[^ ]*' "$log" | head -1)
[[ -n $url ]] || { echo "FAILED: the console did not print its URL"; cat "$log"; exit 1; }
echo "console at $url"
if ! node "$deps/browser_test.mjs" "$url" "$shots"; then cat "$log"; exit 1; fi
shopt -s nullglob
files=("$records"/*.csv)
((${#files[@]} == 1)) || { echo "FAILED: expected one recorded trial, found ${#files[@]}"; exit 1; }
"$cli" check "${files[0]}"
grep -q 'goal_source: the prompted object' "${files[0]}"
kill $pid; wait $pid 2>/dev/null || true

# Replay of a simulated trial, with the predictor's probabilities.
"$cli" simulate --trials 1 --seed 3 --out "$records/sim" > /dev/null
"$cli" console --port 0 --replay "$records/sim/trial_000.csv" --duration 60 > "$log" 2>&1 &
pid=$!
for _ in $(seq 100); do grep -q 'http://' "$log" && break; sleep 0.1; done
url=$(grep -o 'http://[^ ]*' "$log" | head -1)
[[ -n $url ]] || { echo "FAILED: the replay console did not print its URL"; cat "$log"; exit 1; }
if ! node "$deps/browser_test.mjs" "$url" "$shots" replay; then cat "$log"; exit 1; fi
echo "screenshots in $shots"

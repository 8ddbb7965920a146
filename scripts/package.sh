#!/usr/bin/env bash
# The library as its users get it, from an existing Release build in build/ (CI stage):
#   1. cmake --install into build/stage; the examples configured out of tree against it
#      (find_package with CMAKE_PREFIX_PATH), built and run; one example built with pkg-config;
#      every installed header compiled on its own (no private header leaks into the API);
#   2. the API reference (Doxygen; any warning fails);
#   3. the Debian package (cpack -G DEB), installed with dpkg -i, `intentguide --version` and
#      `intentguide demo --trials 1` and `evaluate --method lstm,trajectron` (the installed models)
#      run from the PATH, then removed again.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
stage=$root/build/stage
version=$(sed -n 's/^CMAKE_PROJECT_VERSION:STATIC=//p' build/CMakeCache.txt)

missing=()
for p in doxygen dpkg-dev file curl; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  apt-get -o DPkg::Lock::Timeout=600 update -qq
  DEBIAN_FRONTEND=noninteractive apt-get -o DPkg::Lock::Timeout=600 install -y -qq "${missing[@]}"
  # Doxygen was not there when build/ was configured: configure again so the docs target exists.
  cmake -S . -B build > build/reconfigure.log
fi

echo "=== install into build/stage, examples against it ==="
rm -rf "$stage" build/examples-installed
cmake --install build --prefix "$stage" > build/install.log
cmake -S examples -B build/examples-installed -DCMAKE_PREFIX_PATH="$stage" -DCMAKE_BUILD_TYPE=Release > build/examples-installed.log
cmake --build build/examples-installed -j "$(nproc)"
INTENTGUIDE_MODELS="$stage/share/intentguide/models" \
  bash tests/examples/test_examples.sh build/examples-installed "$stage/bin/intentguide"

echo "=== find_package promises: components load alone, unknown ones and old versions are refused ==="
for check in intent_only missing_component old_version; do
  rm -rf build/consumer
  cmake -S tests/package/consumer -B build/consumer -DCMAKE_PREFIX_PATH="$stage" -DCHECK=$check 2>&1 | grep -E "^-- (intentguide|unknown|request)|Error|error" \
    || { echo "find_package check $check failed"; exit 1; }
done

echo "=== pkg-config: goal_over_time with intentguide-intent.pc ==="
export PKG_CONFIG_PATH="$stage/lib/pkgconfig"
pkg-config --exists --print-errors intentguide-intent
# shellcheck disable=SC2046
g++ -O2 -o build/examples-installed/goal_over_time_pc examples/goal_over_time.cpp $(pkg-config --cflags --libs intentguide-intent)
"$stage/bin/intentguide" simulate --scene objects3 --trials 1 --seed 5 --out build/examples-installed/trials > /dev/null
INTENTGUIDE_MODELS="$stage/share/intentguide/models" build/examples-installed/goal_over_time_pc build/examples-installed/trials/trial_000.csv | tail -1

echo "=== installed headers compile on their own ==="
hdr_dir=build/examples-installed/headers
mkdir -p "$hdr_dir"
cflags=$(pkg-config --cflags intentguide-session intentguide-sim intentguide-keras intentguide-perception_core)
find "$stage/include/intentguide" -name '*.hpp' | sort | xargs -P "$(nproc)" -I{} \
  sh -c 'echo "#include \"$1\"" | g++ -std=c++20 -fsyntax-only -Wall -Wextra -Werror '"$cflags"' -x c++ - || { echo "not self-contained: $1"; exit 255; }' _ {}
echo "$(find "$stage/include/intentguide" -name '*.hpp' | wc -l) installed headers compile alone"

echo "=== API reference (Doxygen, warnings are errors) ==="
if ! cmake --build build --target docs; then
  cat build/docs/doxygen-warnings.log
  exit 1
fi
echo "API reference: build/docs/api/html/index.html"

echo "=== Debian package ==="
(cd build && cpack -G DEB > package.log) || { cat build/package.log; exit 1; }
deb=$(ls build/package/intentguide_"${version}"_*.deb)
dpkg-deb --info "$deb" | grep -E "Package|Version|Depends" | cut -c1-300
dpkg -i "$deb"
trap 'dpkg -r intentguide > /dev/null' EXIT
[[ $(command -v intentguide) == /usr/bin/intentguide ]]
intentguide --version
[[ $(intentguide --version) == "intentguide $version" ]]
grep -q "BSD 3-Clause" /usr/share/doc/intentguide/copyright
demo=$(mktemp -d)
(cd "$demo" && intentguide demo --trials 1 --out demo > demo.log) || { cat "$demo/demo.log"; exit 1; }
test -s "$demo/demo/summary.md"
# The installed models: the LSTMs and the Robot Trajectron-style baseline's, found from /usr/bin.
for m in intent_ee_axis intent_heading trajectron; do test -s "/usr/share/intentguide/models/$m.igm"; done
intentguide simulate --trials 2 --seed 5 --out "$demo/trials" --no-progress > /dev/null
(cd "$demo" && intentguide evaluate --trials trials --method lstm,trajectron > evaluate.log) || { cat "$demo/evaluate.log"; exit 1; }
grep -q "^trajectron " "$demo/evaluate.log" || { cat "$demo/evaluate.log"; exit 1; }
# The console finds its installed page and serves it.
intentguide console --port 0 --duration 3 --record "$demo/rec" > "$demo/console.log" 2>&1 &
for _ in $(seq 50); do grep -q 'http://' "$demo/console.log" && break; sleep 0.1; done
url=$(grep -o 'http://[^ ]*' "$demo/console.log" | head -1)
[[ -n $url ]] || { cat "$demo/console.log"; exit 1; }
curl -sf "${url}node_modules/three/build/three.module.js" > /dev/null || { echo "the installed console does not serve three.js"; exit 1; }
curl -sf "${url}app.js" > /dev/null
wait
rm -rf "$demo"
echo "package: $deb installs and runs"

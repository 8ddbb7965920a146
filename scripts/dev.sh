#!/usr/bin/env bash
# One entry point for a fresh Debian 12 machine (as root): installs the Debian packages the
# build needs, configures and builds into build/, then runs the demo or the test suite.
#   bash scripts/dev.sh demo    # build, then the simulated teleoperation demo
#   bash scripts/dev.sh test    # build, then every test (ctest)
#   bash scripts/dev.sh deps    # only install the packages
set -euo pipefail
cd "$(dirname "$0")/.."
action=${1:-test}

packages=(
  cmake g++ make pkg-config ccache
  libeigen3-dev liborocos-kdl-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libfmt-dev libspdlog-dev
  libhdf5-dev libtorch-dev libopenblas0-pthread libpcl-dev
  googletest libgtest-dev libgmock-dev libbenchmark-dev
  ros-core libroscpp-dev libstd-msgs-dev libgeometry-msgs-dev libsensor-msgs-dev libvisualization-msgs-dev
  libtf2-ros-dev libroslz4-dev libbz2-dev python3-rosbag python3-std-msgs python3-geometry-msgs python3-sensor-msgs
  cyclonedds-dev cyclonedds-tools libsqlite3-dev sqlite3 libcivetweb-dev chromium
)

install_deps() {
  local missing=()
  for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  # npm (three.js for the console page, puppeteer-core for its browser test): the machine's
  # Node.js when it has one (its npm comes with it), else Debian's.
  command -v npm > /dev/null || missing+=(nodejs npm)
  if ((${#missing[@]})); then
    echo "installing: ${missing[*]}"
    local sudo=""
    [[ $(id -u) -ne 0 ]] && sudo="sudo"
    $sudo apt-get -o DPkg::Lock::Timeout=600 update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get -o DPkg::Lock::Timeout=600 install -y -qq "${missing[@]}"
  fi
}

build() {
  local jobs
  jobs=$(nproc)
  source scripts/ccache-env.sh
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release ${INTENTGUIDE_CMAKE_ARGS:-}
  cmake --build build -j "$jobs"
}

case "$action" in
  deps) install_deps ;;
  build) install_deps; build ;;
  demo) install_deps; build; ./build/bin/intentguide demo --out build/demo ;;
  test) install_deps; build; ctest --test-dir build --output-on-failure -j "$(nproc)" ;;
  *) echo "usage: $0 demo|test|build|deps" >&2; exit 2 ;;
esac

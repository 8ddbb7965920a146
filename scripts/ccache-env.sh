# Sourced by scripts/dev.sh and .ci/run: ccache (Debian) for every configure of the shell
# (Release, the sanitizer and fuzz presets, the out-of-tree examples), with paths relative to
# the clone so that a fresh clone reuses the cache.
if command -v ccache > /dev/null; then
  export CMAKE_C_COMPILER_LAUNCHER=ccache CMAKE_CXX_COMPILER_LAUNCHER=ccache
  export CCACHE_BASEDIR=$PWD CCACHE_NOHASHDIR=1 CCACHE_MAXSIZE=${CCACHE_MAXSIZE:-12G}
fi

# Shared by scripts/test and scripts/demo: install what is missing, configure, build.
# Debian packages the build needs (Debian 12 names).
SPART_PACKAGES=(cmake g++ ninja-build ccache libeigen3-dev nlohmann-json3-dev libgtest-dev libcli11-dev liburdfdom-dev libexpat1-dev libbenchmark-dev)

# scripts/bench: Python's venv and pip for PyPI `pin` (Pinocchio's headers).
SPART_PIN_PACKAGES=(python3 python3-venv python3-pip)

# The sanitizer build (debug-asan) and the fuzzers (tests/fuzz): clang with libFuzzer and the
# sanitizer runtimes.
SPART_FUZZ_PACKAGES=(clang libclang-rt-14-dev)

# Cortex-M images (examples/embedded): the bare-metal GNU toolchain with newlib, and QEMU.
SPART_EMBEDDED_PACKAGES=(gcc-arm-none-eabi libstdc++-arm-none-eabi-newlib libnewlib-arm-none-eabi qemu-system-arm)

# The test suite cross-compiled for aarch64 Linux (clang, with the GNU cross toolchain's libstdc++
# and binutils) and run under qemu-user (the aarch64 preset); googletest holds the sources
# GoogleTest is built from for the target.
SPART_AARCH64_PACKAGES=(clang g++-aarch64-linux-gnu qemu-user googletest)

spart_root() { cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd; }

# Install the packages that are missing; when not root, say exactly which ones.
spart_install() {
  local missing=()
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  if [ "$(id -u)" -ne 0 ]; then
    echo "spart: missing Debian packages: ${missing[*]}" >&2
    echo "spart: install them with:  sudo apt-get install ${missing[*]}" >&2
    return 1
  fi
  echo "spart: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq || { echo "spart: apt-get update failed" >&2; return 1; }
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null ||
    { echo "spart: apt-get install ${missing[*]} failed" >&2; return 1; }
}

# The compiler cache (docs/testing.md, "The compiler cache"): every build the scripts make compiles
# through ccache, one cache per user that all clones share, outside the clone:
# $CCACHE_DIR if set, else ${XDG_CACHE_HOME:-~/.cache}/spart/ccache, at most $CCACHE_MAXSIZE if set,
# else 2 GiB (the whole run's entries take about 0.1 GiB). SPART_CCACHE=0 turns it off.
# Paths under the clone's parent folder (the clone, and ../shared beside it) are hashed relative
# to the build folder, so a clone in another folder hits the same entries; the compile folder is
# not hashed (it only names the debug information's compile directory). spart_ccache_setup
# exports the settings (nested configures, such as the package-consumer test's, see them) and sets
# SPART_CMAKE_LAUNCHER, the launcher arguments for a configure.
SPART_CACHE_DIR=${XDG_CACHE_HOME:-$HOME/.cache}/spart  # also the fuzzer's corpus (scripts/test)
spart_ccache_setup() {
  if [ "${SPART_CCACHE:-1}" = 0 ] || ! command -v ccache >/dev/null; then
    [ "${SPART_CCACHE:-1}" = 0 ] || echo "spart: ccache not found: compiling without the compiler cache" >&2
    SPART_CMAKE_LAUNCHER=(-DCMAKE_C_COMPILER_LAUNCHER= -DCMAKE_CXX_COMPILER_LAUNCHER=)
    unset CMAKE_C_COMPILER_LAUNCHER CMAKE_CXX_COMPILER_LAUNCHER
    SPART_CCACHE=0
    return 0
  fi
  local parent
  parent=$(cd "$(spart_root)/.." && pwd)
  [ "$parent" != / ] || parent=$(spart_root)
  export CCACHE_DIR=${CCACHE_DIR:-$SPART_CACHE_DIR/ccache}
  export CCACHE_BASEDIR=$parent CCACHE_NOHASHDIR=1 CCACHE_MAXSIZE=${CCACHE_MAXSIZE:-2G}
  export CMAKE_C_COMPILER_LAUNCHER=ccache CMAKE_CXX_COMPILER_LAUNCHER=ccache
  SPART_CMAKE_LAUNCHER=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  SPART_CCACHE=1
}

# The cache's counters (hits, misses), to report a run's share: spart_ccache_counts prints
# "hits misses" of the cache so far; spart_ccache_report START_HITS START_MISSES prints the run's.
spart_ccache_counts() {
  [ "${SPART_CCACHE:-0}" = 1 ] || { echo "0 0"; return 0; }
  ccache --print-stats | awk -F'\t' '$1 == "direct_cache_hit" || $1 == "preprocessed_cache_hit" { h += $2 }
    $1 == "cache_miss" { m += $2 } END { print h + 0, m + 0 }'
}
spart_ccache_report() {
  [ "${SPART_CCACHE:-0}" = 1 ] || { echo "spart: compiler cache: off"; return 0; }
  local hits misses size
  read -r hits misses < <(spart_ccache_counts)
  hits=$((hits - $1)) misses=$((misses - $2))
  size=$(ccache --print-stats | awk -F'\t' '$1 == "cache_size_kibibyte" { printf "%.0f", $2 / 1024 }')
  if [ $((hits + misses)) -eq 0 ]; then
    echo "spart: compiler cache: nothing compiled ($CCACHE_DIR: $size MiB, limit $CCACHE_MAXSIZE)"
  else
    echo "spart: compiler cache: $hits hits, $misses misses, hit rate $((100 * hits / (hits + misses))) %" \
      "($CCACHE_DIR: $size MiB, limit $CCACHE_MAXSIZE)"
  fi
}

# Configure and build a preset (default: release); further arguments name the only targets
# to build (default: all of the preset's).
spart_build() {
  local preset=${1:-release}
  shift || true
  local targets=()
  [ $# -gt 0 ] && targets=(--target "$@")
  cmake --preset "$preset" "${SPART_CMAKE_LAUNCHER[@]}" >/dev/null || { echo "spart: configure ($preset) failed" >&2; return 1; }
  cmake --build --preset "$preset" -j "$(nproc)" "${targets[@]}" || { echo "spart: build ($preset) failed" >&2; return 1; }
}

# Run CTest: spart_ctest NAME CTEST-ARGUMENTS... (NAME names the run). In the foreground here;
# scripts/test replaces it to run the tests beside its next build.
spart_ctest() {
  shift
  ctest "$@"
}

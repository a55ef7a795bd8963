# Shared by scripts/test and scripts/demo: install what is missing, configure, build.
# Debian packages the build needs (Debian 12 names); ccache is installed by spart_ccache_setup.
SPART_PACKAGES=(cmake g++ ninja-build libeigen3-dev nlohmann-json3-dev libgtest-dev libcli11-dev liburdfdom-dev libexpat1-dev libbenchmark-dev)

# scripts/bench: Python's venv and pip for PyPI `pin` (Pinocchio's headers).
SPART_PIN_PACKAGES=(python3 python3-venv python3-pip)

# The Python package (pyproject.toml, docs/python.md): Python's headers, venv and pip.
SPART_PYTHON_PACKAGES=(python3 python3-dev python3-venv python3-pip)
# What the package is built and tested with, from PyPI: the versions CI tests (pyproject.toml also
# accepts later minor versions of nanobind and scikit-build-core, as a user's pip picks them).
SPART_PYTHON_BUILD_REQUIREMENTS=("nanobind==3.1.*" "scikit-build-core==1.1.*" "numpy>=2")
SPART_PYTHON_TEST_REQUIREMENTS=(pytest "pin==${SPART_PIN_VERSION:-4.1.0}" "dask[distributed]==2026.8.*" "pyarrow==26.*" pandas matplotlib)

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
# not hashed (it only names the debug information's compile directory). The launcher carries
# these settings, so that a build by hand in a folder the scripts configured uses the same cache
# the same way; they are also exported for nested configures (the package-consumer test's).
# spart_ccache_setup sets SPART_CMAKE_LAUNCHER (C++) and SPART_CMAKE_C_LAUNCHER (C), the
# arguments for a configure.
SPART_CACHE_DIR=${XDG_CACHE_HOME:-$HOME/.cache}/spart  # also the fuzzer's corpus (scripts/test)
spart_ccache_setup() {
  SPART_CCACHE=${SPART_CCACHE:-1}
  if [ "$SPART_CCACHE" != 0 ]; then
    spart_install ccache || true  # as root it installs it; otherwise it says how
    if ! command -v ccache >/dev/null; then
      echo "spart: ccache is not installed: compiling without the compiler cache" >&2
      SPART_CCACHE=0
    fi
  fi
  if [ "$SPART_CCACHE" = 0 ]; then
    SPART_CMAKE_LAUNCHER=(-DCMAKE_CXX_COMPILER_LAUNCHER=)
    SPART_CMAKE_C_LAUNCHER=(-DCMAKE_C_COMPILER_LAUNCHER=)
    unset CMAKE_C_COMPILER_LAUNCHER CMAKE_CXX_COMPILER_LAUNCHER
    return 0
  fi
  SPART_CCACHE=1
  local parent launcher
  parent=$(cd "$(spart_root)/.." && pwd -P)  # physical, as the compiler sees the paths
  [ "$parent" != / ] || parent=$(cd "$(spart_root)" && pwd -P)
  export CCACHE_DIR=${CCACHE_DIR:-$SPART_CACHE_DIR/ccache}
  export CCACHE_BASEDIR=$parent CCACHE_NOHASHDIR=1 CCACHE_MAXSIZE=${CCACHE_MAXSIZE:-2Gi}
  launcher="env;CCACHE_DIR=$CCACHE_DIR;CCACHE_BASEDIR=$CCACHE_BASEDIR;CCACHE_NOHASHDIR=1;CCACHE_MAXSIZE=$CCACHE_MAXSIZE;ccache"
  export CMAKE_C_COMPILER_LAUNCHER=$launcher CMAKE_CXX_COMPILER_LAUNCHER=$launcher
  SPART_CMAKE_LAUNCHER=("-DCMAKE_CXX_COMPILER_LAUNCHER=$launcher")
  SPART_CMAKE_C_LAUNCHER=("-DCMAKE_C_COMPILER_LAUNCHER=$launcher")
}

# The cache's counters, to report a run's share: spart_ccache_counts prints "hits misses MiB" of the
# cache so far (0 0 0 when it cannot be read); spart_ccache_report START_HITS START_MISSES prints
# the run's. Neither fails (the report runs in scripts/test's exit trap).
spart_ccache_counts() {
  local stats
  if [ "${SPART_CCACHE:-0}" != 1 ] || ! stats=$(ccache --print-stats 2>/dev/null); then
    echo "0 0 0"
    return 0
  fi
  awk -F'\t' '$1 == "direct_cache_hit" || $1 == "preprocessed_cache_hit" { h += $2 }
    $1 == "cache_miss" { m += $2 } $1 == "cache_size_kibibyte" { k = $2 }
    END { printf "%d %d %.0f\n", h, m, k / 1024 }' <<<"$stats"
}
spart_ccache_report() {
  local hits misses size
  if [ "${SPART_CCACHE:-0}" != 1 ]; then
    echo "spart: compiler cache: off"
    return 0
  fi
  read -r hits misses size < <(spart_ccache_counts)
  hits=$((hits - ${1:-0})) misses=$((misses - ${2:-0}))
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

# The Python package installed into build/python-venv (made when missing) from this checkout:
# its build requirements from PyPI once, then `pip install --no-build-isolation .`, which builds
# the extension in build/python/<wheel tag> (kept between runs, through the compiler cache). The
# test requirements (pytest, Pinocchio's `pin`: the larger download) install meanwhile, beside
# the compile. SPART_PYTHON picks the interpreter (default python3).
spart_python_install() {
  local venv=build/python-venv python=${SPART_PYTHON:-python3} tests=
  spart_install "${SPART_PYTHON_PACKAGES[@]}"
  if [ ! -x "$venv/bin/python" ]; then
    "$python" -m venv "$venv" || { echo "spart: $python -m venv $venv failed" >&2; return 1; }
  fi
  local pip=("$venv/bin/pip" install -q --disable-pip-version-check)
  if ! "$venv/bin/python" -c "import nanobind, scikit_build_core, numpy" 2>/dev/null; then
    echo "spart: installing ${SPART_PYTHON_BUILD_REQUIREMENTS[*]} into $venv (PyPI)"
    "${pip[@]}" "${SPART_PYTHON_BUILD_REQUIREMENTS[@]}" ||
      { echo "spart: pip install into $venv failed (no access to PyPI?)" >&2; return 1; }
  fi
  if ! "$venv/bin/python" -c "import pytest, pinocchio, distributed, pyarrow, pandas, matplotlib" 2>/dev/null; then
    echo "spart: installing ${SPART_PYTHON_TEST_REQUIREMENTS[*]} into $venv (PyPI), beside the build"
    "${pip[@]}" "${SPART_PYTHON_TEST_REQUIREMENTS[@]}" &
    tests=$!
  fi
  local built=0
  "${pip[@]}" --no-build-isolation . || built=$?
  if [ -n "$tests" ] && ! wait "$tests"; then
    echo "spart: pip install ${SPART_PYTHON_TEST_REQUIREMENTS[*]} failed (no access to PyPI?)" >&2
    return 1
  fi
  [ "$built" -eq 0 ] || { echo "spart: building the Python package failed" >&2; return 1; }
}

# Run CTest: spart_ctest NAME CTEST-ARGUMENTS... (NAME names the run). In the foreground here;
# scripts/test replaces it to run the tests beside its next build.
spart_ctest() {
  shift
  ctest "$@"
}

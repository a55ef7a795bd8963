# Shared by scripts/test and scripts/demo: install what is missing, configure, build.
# Debian packages the build needs (Debian 12 names).
SPART_PACKAGES=(cmake g++ ninja-build libeigen3-dev nlohmann-json3-dev libgtest-dev libcli11-dev liburdfdom-dev libexpat1-dev libbenchmark-dev)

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

# Configure and build a preset (default: release); further arguments name the only targets
# to build (default: all of the preset's).
spart_build() {
  local preset=${1:-release}
  shift || true
  local targets=()
  [ $# -gt 0 ] && targets=(--target "$@")
  cmake --preset "$preset" >/dev/null || { echo "spart: configure ($preset) failed" >&2; return 1; }
  cmake --build --preset "$preset" -j "$(nproc)" "${targets[@]}" || { echo "spart: build ($preset) failed" >&2; return 1; }
}

# Run CTest: spart_ctest NAME CTEST-ARGUMENTS... (NAME names the run). In the foreground here;
# scripts/test replaces it to run the tests beside its next build.
spart_ctest() {
  shift
  ctest "$@"
}

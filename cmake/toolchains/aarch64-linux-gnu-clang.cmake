# 64-bit ARM Linux as aarch64-linux-gnu.cmake, compiled by clang (--target=aarch64-linux-gnu)
# against the GNU cross toolchain's libstdc++ and binutils: Debian clang and
# g++-aarch64-linux-gnu. clang compiles spart's Eigen-heavy test suite in less than half GCC's
# time; the aarch64 preset (CI's suite on aarch64) uses this file.
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(SPART_LINUX_TRIPLE aarch64-linux-gnu)
set(SPART_LINUX_QEMU qemu-aarch64)
set(SPART_LINUX_COMPILER clang)
include(${CMAKE_CURRENT_LIST_DIR}/linux-cross.cmake)

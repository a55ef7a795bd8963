# 64-bit ARM Linux (e.g. a Cortex-A53/A72 flight computer, Raspberry Pi 4, Jetson): Debian
# g++-aarch64-linux-gnu; programs and tests run here through qemu-user (qemu-aarch64).
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
# The target's sysroot, and /usr for Debian's multiarch libraries (lib/aarch64-linux-gnu) and for
# architecture-independent packages such as Eigen (share/eigen3/cmake). Host libraries in
# lib/x86_64-linux-gnu are not searched (CMAKE_LIBRARY_ARCHITECTURE).
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH /usr/aarch64-linux-gnu /usr)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64 -L /usr/aarch64-linux-gnu)

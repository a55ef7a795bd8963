# 32-bit ARM Linux with hardware floating point (ARMv7-A, e.g. Cortex-A7/A9 boards): Debian
# g++-arm-linux-gnueabihf; programs and tests run here through qemu-user (qemu-arm).
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR armv7l)
set(CMAKE_C_COMPILER arm-linux-gnueabihf-gcc)
set(CMAKE_CXX_COMPILER arm-linux-gnueabihf-g++)
# The target's sysroot, and /usr for Debian's multiarch libraries (lib/arm-linux-gnueabihf) and for
# architecture-independent packages such as Eigen (share/eigen3/cmake). Host libraries in
# lib/x86_64-linux-gnu are not searched (CMAKE_LIBRARY_ARCHITECTURE).
set(CMAKE_LIBRARY_ARCHITECTURE arm-linux-gnueabihf)
set(CMAKE_FIND_ROOT_PATH /usr/arm-linux-gnueabihf /usr)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-arm -L /usr/arm-linux-gnueabihf)

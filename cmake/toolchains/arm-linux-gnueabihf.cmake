# 32-bit ARM Linux with hardware floating point (ARMv7-A, e.g. Cortex-A7/A9 boards): Debian
# g++-arm-linux-gnueabihf; programs and tests run here through qemu-user (qemu-arm).
set(CMAKE_SYSTEM_PROCESSOR armv7l)
set(SPART_LINUX_TRIPLE arm-linux-gnueabihf)
set(SPART_LINUX_QEMU qemu-arm)
include(${CMAKE_CURRENT_LIST_DIR}/linux-cross.cmake)

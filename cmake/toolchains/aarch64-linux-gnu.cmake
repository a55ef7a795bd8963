# 64-bit ARM Linux (e.g. a Cortex-A53/A72 flight computer, Raspberry Pi 4, Jetson): Debian
# g++-aarch64-linux-gnu; programs and tests run here through qemu-user (qemu-aarch64).
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(SPART_LINUX_TRIPLE aarch64-linux-gnu)
set(SPART_LINUX_QEMU qemu-aarch64)
include(${CMAKE_CURRENT_LIST_DIR}/linux-cross.cmake)

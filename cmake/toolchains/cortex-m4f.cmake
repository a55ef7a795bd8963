# Cortex-M4F with the single-precision FPU (e.g. STM32F4, nRF52): Scalar = float (double
# would run in software); -Wdouble-promotion flags every silent promotion to double.
# QEMU: mps2-an386. Use: cmake -S examples/embedded -B build/m4f --toolchain cmake/toolchains/cortex-m4f.cmake
set(SPART_ARM_CPU "-mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard")
set(SPART_ARM_QEMU_MACHINE mps2-an386)
set(SPART_ARM_SCALAR float)
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi.cmake)

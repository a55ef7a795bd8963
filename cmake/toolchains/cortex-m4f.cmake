# Cortex-M4F with the single-precision FPU (e.g. STM32F4, nRF52): Scalar = float (double
# would run in software); -Wdouble-promotion flags every silent promotion to double.
# QEMU: mps2-an386. Use: cmake -S <your project> -B build/m4f --toolchain $PWD/cmake/toolchains/cortex-m4f.cmake
# (an absolute path; examples/embedded/CMakeLists.txt shows the images' own command).
set(SPART_ARM_CPU "-mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard")
set(SPART_ARM_QEMU_MACHINE mps2-an386)
set(SPART_ARM_SCALAR float)
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi.cmake)

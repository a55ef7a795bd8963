# Cortex-M7 with the double-precision FPU (e.g. STM32H7, i.MX RT): Scalar = double.
# QEMU: mps2-an500. Use: cmake -S <your project> -B build/m7 --toolchain $PWD/cmake/toolchains/cortex-m7.cmake
# (an absolute path; examples/embedded/CMakeLists.txt shows the images' own command).
set(SPART_ARM_CPU "-mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard")
set(SPART_ARM_QEMU_MACHINE mps2-an500)
set(SPART_ARM_SCALAR double)
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi.cmake)

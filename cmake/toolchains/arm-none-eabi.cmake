# Shared part of the Cortex-M toolchain files (bare metal, GNU Arm Embedded: Debian
# gcc-arm-none-eabi + libstdc++-arm-none-eabi-newlib). Include it after setting SPART_ARM_CPU
# (compiler flags for the core) and SPART_ARM_QEMU_MACHINE (the mps2 board that emulates it).
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)  # no startup code to link a test program with

# The rules the core keeps: no exceptions, no RTTI, no thread-safe statics or atexit (no RTOS);
# sections per function so that the linker drops what is unused.
set(SPART_ARM_COMMON "${SPART_ARM_CPU} -mthumb -ffunction-sections -fdata-sections")
set(CMAKE_C_FLAGS_INIT "${SPART_ARM_COMMON}")
set(CMAKE_CXX_FLAGS_INIT
    "${SPART_ARM_COMMON} -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit")
set(CMAKE_ASM_FLAGS_INIT "${SPART_ARM_COMMON}")
# newlib-nano (memcpy/memset, libm) and libnosys's stubs; gc-sections. Your project brings the
# startup code and linker script of its part (a vendor's, or examples/embedded's with
# -nostartfiles); newlib's crt0 links when you do not.
set(CMAKE_EXE_LINKER_FLAGS_INIT "--specs=nano.specs --specs=nosys.specs -Wl,--gc-sections")

set(CMAKE_FIND_ROOT_PATH /usr/lib/arm-none-eabi)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# Tests run an image on QEMU's model of the board (only an image with a vector table and the
# board's memory map, like examples/embedded's, boots there); semihosting carries its output and
# exit status (docs/embedded.md). CTest appends the image's path after -kernel.
set(CMAKE_CROSSCOMPILING_EMULATOR
    qemu-system-arm -M ${SPART_ARM_QEMU_MACHINE} -display none -monitor none -serial null
    -chardev stdio,id=semihost -semihosting-config enable=on,target=native,chardev=semihost -kernel)

# Shared part of the ARM Linux toolchain files: Debian's cross compilers for the GNU triple
# SPART_LINUX_TRIPLE (SPART_LINUX_COMPILER gcc: <triple>-g++; clang: clang++ --target=<triple>,
# with the GNU cross toolchain's libstdc++, C library and binutils), programs and tests run here
# through qemu-user (SPART_LINUX_QEMU).
set(CMAKE_SYSTEM_NAME Linux)
if(SPART_LINUX_COMPILER STREQUAL "clang")
  set(CMAKE_C_COMPILER clang)
  set(CMAKE_CXX_COMPILER clang++)
  set(CMAKE_C_COMPILER_TARGET ${SPART_LINUX_TRIPLE})
  set(CMAKE_CXX_COMPILER_TARGET ${SPART_LINUX_TRIPLE})
else()
  set(CMAKE_C_COMPILER ${SPART_LINUX_TRIPLE}-gcc)
  set(CMAKE_CXX_COMPILER ${SPART_LINUX_TRIPLE}-g++)
endif()
# The target's sysroot, and /usr for Debian's multiarch libraries (lib/<triple>) and for
# architecture-independent packages such as Eigen (share/eigen3/cmake). Host libraries in
# lib/x86_64-linux-gnu are not searched (CMAKE_LIBRARY_ARCHITECTURE).
set(CMAKE_LIBRARY_ARCHITECTURE ${SPART_LINUX_TRIPLE})
set(CMAKE_FIND_ROOT_PATH /usr/${SPART_LINUX_TRIPLE} /usr)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
set(CMAKE_CROSSCOMPILING_EMULATOR ${SPART_LINUX_QEMU} -L /usr/${SPART_LINUX_TRIPLE})

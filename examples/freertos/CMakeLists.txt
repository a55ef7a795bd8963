# The NPS controller as FreeRTOS tasks on Cortex-M (docs/embedded.md, "Running under FreeRTOS"):
# a project of its own, configured with a Cortex-M toolchain file, the host program that makes
# the expected values and a FreeRTOS-Kernel checkout (from the top of the repository; absolute
# paths):
#   cmake -S examples/freertos -B build/freertos-m7 -G Ninja --toolchain $PWD/cmake/toolchains/cortex-m7.cmake \
#         -DSPART_FREERTOS_REFERENCE=$PWD/build/release/examples/spart-freertos-reference \
#         -DFREERTOS_KERNEL_PATH=<FreeRTOS-Kernel>
#   cmake --build build/freertos-m7 && ctest --test-dir build/freertos-m7
# (scripts/embedded --freertos does all of it for both cores.)
cmake_minimum_required(VERSION 3.25)
project(spart_freertos LANGUAGES C CXX)

if(NOT CMAKE_CROSSCOMPILING OR NOT SPART_ARM_QEMU_MACHINE)
  message(FATAL_ERROR "configure with a Cortex-M toolchain file (cmake/toolchains/cortex-m7.cmake or cortex-m4f.cmake)")
endif()
set(SPART_FREERTOS_REFERENCE "" CACHE FILEPATH "host build of spart-freertos-reference (examples/freertos/reference.cpp)")
if(NOT EXISTS "${SPART_FREERTOS_REFERENCE}")
  message(FATAL_ERROR "SPART_FREERTOS_REFERENCE: give the host's spart-freertos-reference program (built by the release preset)")
endif()

# The kernel: a checkout outside the project, as FreeRTOS projects consume it.
set(FREERTOS_KERNEL_PATH "$ENV{FREERTOS_KERNEL_PATH}" CACHE PATH "FreeRTOS-Kernel checkout (V11.3.0 is the tested release)")
option(SPART_FETCH_FREERTOS "Download FreeRTOS-Kernel V11.3.0 (needs the network) when FREERTOS_KERNEL_PATH is not given" OFF)
if(NOT EXISTS "${FREERTOS_KERNEL_PATH}/tasks.c" AND SPART_FETCH_FREERTOS)
  include(FetchContent)
  FetchContent_Declare(freertos_kernel_source GIT_REPOSITORY https://github.com/FreeRTOS/FreeRTOS-Kernel.git
                       GIT_TAG V11.3.0 GIT_SHALLOW TRUE)
  FetchContent_GetProperties(freertos_kernel_source)
  if(NOT freertos_kernel_source_POPULATED)
    FetchContent_Populate(freertos_kernel_source)
  endif()
  set(FREERTOS_KERNEL_PATH ${freertos_kernel_source_SOURCE_DIR})
endif()
if(NOT EXISTS "${FREERTOS_KERNEL_PATH}/tasks.c")
  message(WARNING "spart: no FreeRTOS kernel, so the FreeRTOS images are NOT built. Give a FreeRTOS-Kernel "
    "checkout as -DFREERTOS_KERNEL_PATH=<dir> or in the environment variable FREERTOS_KERNEL_PATH "
    "(git clone --depth 1 --branch V11.3.0 https://github.com/FreeRTOS/FreeRTOS-Kernel.git), "
    "or configure with -DSPART_FETCH_FREERTOS=ON to download it.")
  return()
endif()

# Our FreeRTOSConfig.h, the port of the core, no FREERTOS_HEAP (static allocation only).
add_library(freertos_config INTERFACE)
target_include_directories(freertos_config SYSTEM INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/config)
if(SPART_ARM_QEMU_MACHINE STREQUAL "mps2-an500")
  set(FREERTOS_PORT GCC_ARM_CM7 CACHE STRING "FreeRTOS port")
else()
  set(FREERTOS_PORT GCC_ARM_CM4F CACHE STRING "FreeRTOS port")
endif()
add_subdirectory(${FREERTOS_KERNEL_PATH} freertos_kernel EXCLUDE_FROM_ALL)
foreach(kernel_target freertos_kernel freertos_kernel_port)
  target_compile_options(${kernel_target} PRIVATE -O2)
endforeach()

# The header-only core as a sub-project (its tests and tools stay off); Eigen from the host.
set(Eigen3_DIR /usr/share/eigen3/cmake CACHE PATH "Eigen's CMake config (header-only, the host's)")
set(SPART_BUILD_IO OFF CACHE BOOL "" FORCE)  # the images use the core only
add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../.. spart)
include(${CMAKE_CURRENT_SOURCE_DIR}/../embedded/spart_image.cmake)

add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/expected_rtos.hpp
  COMMAND ${SPART_FREERTOS_REFERENCE} > ${CMAKE_CURRENT_BINARY_DIR}/expected_rtos.hpp
  DEPENDS ${SPART_FREERTOS_REFERENCE} ${CMAKE_CURRENT_SOURCE_DIR}/flight_loop.hpp
  COMMENT "expected values from the host")

spart_image(spart_freertos main.cpp ${CMAKE_CURRENT_BINARY_DIR}/expected_rtos.hpp)
target_include_directories(spart_freertos PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(spart_freertos PRIVATE freertos_kernel)

enable_testing()
spart_image_objects_test(spart_freertos_${SPART_ARM_QEMU_MACHINE}_objects_independent_of_the_clone)
# The same image at several emulated clocks (QEMU -icount shift=N: 2^N ns per instruction, so
# 1000 / 2^N MIPS). Each run passes only with every deadline met, the host's outcome, every
# stack margin >= 25 % and status 0. At the slow clock the plant cannot keep 1 kHz: it must miss
# every deadline, catch up the skipped milliseconds, and the loop must keep control (status 2,
# no safe command).
set(SPART_FREERTOS_SHIFTS 2 3 4 CACHE STRING "-icount shifts at which every deadline must be met")
set(SPART_FREERTOS_SLOW_SHIFT 5 CACHE STRING "-icount shift too slow for the plant")
set(run ${CMAKE_COMMAND} -DELF=$<TARGET_FILE:spart_freertos> -DMACHINE=${SPART_ARM_QEMU_MACHINE})
set(script -P ${CMAKE_CURRENT_SOURCE_DIR}/run_image.cmake)
foreach(shift IN LISTS SPART_FREERTOS_SHIFTS)
  add_test(NAME spart_freertos_${SPART_ARM_QEMU_MACHINE}_shift${shift} COMMAND ${run} -DSHIFT=${shift} -DSTATUS=0 ${script})
endforeach()
add_test(NAME spart_freertos_${SPART_ARM_QEMU_MACHINE}_overrun
  COMMAND ${run} -DSHIFT=${SPART_FREERTOS_SLOW_SHIFT} -DSTATUS=2
          "-DEXPECT=task plant: jobs [0-9]+, deadline misses [1-9][0-9][0-9][0-9],.*controller: safe commands 0 .*plant catch-ups [1-9][0-9][0-9][0-9]"
          ${script})
# A control job that ends late, at 125 MIPS: every 100th control job (10 in the run) does 1.5
# million more instructions, 12 ms, more than its period whatever the other tasks take. The
# plant must keep every deadline, the controller must miss 10 and return to control each time,
# tracking the task within the bounds afterwards (the image checks them).
add_test(NAME spart_freertos_${SPART_ARM_QEMU_MACHINE}_late_job
  COMMAND ${run} -DSHIFT=3 -DSTATUS=2 -DARGUMENT=overload=1500000/100
          "-DEXPECT=longer than the 10 ms period by itself.*task plant: jobs 10000, deadline misses 0,.*task controller: jobs [0-9]+, deadline misses 10,.*recovered 10 times.*return to control: within the bounds"
          ${script})
# A burst of plant overruns, at 125 MIPS: every 1000th plant job (10 in the run) does 2 million
# more instructions, 16 ms, and skips 16 releases. Its next job must integrate the milliseconds
# missed, and the loop must return to control within 3 control periods of the burst's end and
# track the task within the bounds afterwards (the image checks them).
add_test(NAME spart_freertos_${SPART_ARM_QEMU_MACHINE}_plant_overload
  COMMAND ${run} -DSHIFT=3 -DSTATUS=2 -DARGUMENT=plant-overload=2000000/1000
          "-DEXPECT=longer than the 1 ms period by itself.*task plant: jobs [0-9]+, deadline misses [1-9][0-9]*,.*recovered 10 times.*plant catch-ups [1-9][0-9]*.*return to control: within the bounds"
          ${script})
add_test(NAME spart_freertos_${SPART_ARM_QEMU_MACHINE}_symbols
  COMMAND ${CMAKE_COMMAND} -DELF=$<TARGET_FILE:spart_freertos> -P ${CMAKE_CURRENT_SOURCE_DIR}/../embedded/check_image.cmake)

# Bare-metal controller images for Cortex-M (docs/embedded.md): a project of its own, configured
# with one of the Cortex-M toolchain files and the host program that makes the expected values
# (from the top of the repository; the paths must be absolute):
#   cmake -S examples/embedded -B build/cortex-m7 -G Ninja --toolchain $PWD/cmake/toolchains/cortex-m7.cmake \
#         -DSPART_EMBEDDED_REFERENCE=$PWD/build/release/examples/spart-embedded-reference
#   cmake --build build/cortex-m7 && ctest --test-dir build/cortex-m7
# (scripts/embedded does all of it for both cores.)
cmake_minimum_required(VERSION 3.25)
project(spart_embedded LANGUAGES C CXX)

if(NOT CMAKE_CROSSCOMPILING OR NOT SPART_ARM_QEMU_MACHINE)
  message(FATAL_ERROR "configure with a Cortex-M toolchain file (cmake/toolchains/cortex-m7.cmake or cortex-m4f.cmake)")
endif()
set(SPART_EMBEDDED_REFERENCE "" CACHE FILEPATH "host build of spart-embedded-reference (examples/embedded/reference.cpp)")
if(NOT EXISTS "${SPART_EMBEDDED_REFERENCE}")
  message(FATAL_ERROR "SPART_EMBEDDED_REFERENCE: give the host's spart-embedded-reference program (built by the release preset)")
endif()

# The header-only core as a sub-project (its tests and tools stay off); Eigen from the host.
set(Eigen3_DIR /usr/share/eigen3/cmake CACHE PATH "Eigen's CMake config (header-only, the host's)")
set(SPART_BUILD_IO OFF CACHE BOOL "" FORCE)  # the images use the core only
add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../.. spart)

add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/expected.hpp
  COMMAND ${SPART_EMBEDDED_REFERENCE} > ${CMAKE_CURRENT_BINARY_DIR}/expected.hpp
  DEPENDS ${SPART_EMBEDDED_REFERENCE} ${CMAKE_CURRENT_SOURCE_DIR}/control_loop.hpp
  COMMENT "expected values from the host")

include(${CMAKE_CURRENT_SOURCE_DIR}/spart_image.cmake)

spart_image(spart_controller main.cpp ${CMAKE_CURRENT_BINARY_DIR}/expected.hpp)
# Instruction counts per call (cost.cpp): QEMU with -icount shift=6 (64 ns per instruction).
spart_image(spart_cost cost.cpp)

enable_testing()
spart_image_objects_test(spart_embedded_${SPART_ARM_QEMU_MACHINE}_objects_independent_of_the_clone)
# The image on QEMU's board: its exit status (0 = outcome matches the host's) decides.
add_test(NAME spart_controller_${SPART_ARM_QEMU_MACHINE} COMMAND spart_controller)
set_tests_properties(spart_controller_${SPART_ARM_QEMU_MACHINE} PROPERTIES TIMEOUT 120
  FAIL_REGULAR_EXPRESSION "MISMATCH;fault")
add_test(NAME spart_cost_${SPART_ARM_QEMU_MACHINE}
  COMMAND qemu-system-arm -M ${SPART_ARM_QEMU_MACHINE} -display none -monitor none -serial null
          -chardev stdio,id=semihost -semihosting-config enable=on,target=native,chardev=semihost
          -icount shift=6 -kernel $<TARGET_FILE:spart_cost>)
set_tests_properties(spart_cost_${SPART_ARM_QEMU_MACHINE} PROPERTIES TIMEOUT 120 FAIL_REGULAR_EXPRESSION "fault")
# No heap, no exceptions in the final image; its section sizes.
foreach(image spart_controller spart_cost)
  add_test(NAME ${image}_symbols
    COMMAND ${CMAKE_COMMAND} -DELF=$<TARGET_FILE:${image}> -P ${CMAKE_CURRENT_SOURCE_DIR}/check_image.cmake)
endforeach()
# The check can fail: an image that uses malloc must be refused.
spart_image(heap_probe heap_probe.cpp)
add_test(NAME spart_image_check_finds_the_heap
  COMMAND ${CMAKE_COMMAND} -DELF=$<TARGET_FILE:heap_probe> -P ${CMAKE_CURRENT_SOURCE_DIR}/check_image.cmake)
# Passes only when the check fails for the right reason (not for a missing file or tool).
set_tests_properties(spart_image_check_finds_the_heap PROPERTIES PASS_REGULAR_EXPRESSION "the image links .*malloc")

# spart_image(<target> <sources>...): a Cortex-M image of examples/embedded's kind (its startup
# code, its linker script for the mps2 boards' memory map, spart's core in the toolchain's
# Scalar), for the bare-metal images and the FreeRTOS ones (examples/freertos).
set(SPART_EMBEDDED_DIR ${CMAKE_CURRENT_LIST_DIR})

# A test that no compile of this build depends on where the clone is, so that the compiler cache
# serves its objects to every clone (docs/testing.md, "The compiler cache").
function(spart_image_objects_test name)
  if(CMAKE_GENERATOR STREQUAL "Ninja")
    get_filename_component(root ${SPART_EMBEDDED_DIR}/../.. ABSOLUTE)
    add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} -DBUILD_NINJA=${CMAKE_BINARY_DIR}/build.ninja -DSOURCE_DIR=${root}
      -P ${root}/tests/ccache/independent_of_the_clone.cmake)
  endif()
endfunction()

function(spart_image target)
  add_executable(${target} ${ARGN} ${SPART_EMBEDDED_DIR}/startup.cpp)
  set_target_properties(${target} PROPERTIES SUFFIX .elf)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_BINARY_DIR} ${SPART_EMBEDDED_DIR})
  target_link_libraries(${target} PRIVATE spart::spart)
  # NDEBUG: an assert would bring fprintf, and with it the heap. EIGEN_NO_IO: no iostream code.
  target_compile_definitions(${target} PRIVATE NDEBUG EIGEN_NO_IO)
  # -fno-math-errno: sqrt without errno (newlib's reentrancy data stays out); -Wstack-usage: any
  # frame over 8 kB or of unbounded size (alloca, variable-length arrays) is an error.
  # -Wno-psabi: GCC's notes that passing some Eigen objects by value changed ABI in GCC 7.1 concern
  # linking with code from older compilers; an image is built by one compiler.
  target_compile_options(${target} PRIVATE -O2 -fno-math-errno -Wall -Wextra -Wpedantic -Wshadow -Wconversion
    -Wstack-usage=8192 -Werror=stack-usage=8192 -Wno-psabi)
  if(SPART_ARM_SCALAR STREQUAL "float")
    target_compile_definitions(${target} PRIVATE SPART_EMBEDDED_FLOAT)
    target_compile_options(${target} PRIVATE -Wdouble-promotion)
  endif()
  # The image brings its own startup code (startup.cpp) and memory map (link.ld).
  target_link_options(${target} PRIVATE -nostartfiles -T ${SPART_EMBEDDED_DIR}/link.ld
    -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/${target}.map)
  set_property(TARGET ${target} APPEND PROPERTY LINK_DEPENDS ${SPART_EMBEDDED_DIR}/link.ld)
endfunction()


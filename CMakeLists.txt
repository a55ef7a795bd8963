cmake_minimum_required(VERSION 3.25)
# One version: spart/version.hpp's macros, read here for the CMake package.
foreach(part MAJOR MINOR PATCH)
  file(STRINGS ${CMAKE_CURRENT_LIST_DIR}/include/spart/version.hpp spart_version_line REGEX "^#define SPART_VERSION_${part} [0-9]+$")
  string(REGEX MATCH "[0-9]+$" spart_version_${part} "${spart_version_line}")
  if(spart_version_${part} STREQUAL "")
    message(FATAL_ERROR "spart: no SPART_VERSION_${part} in include/spart/version.hpp")
  endif()
endforeach()
project(spart VERSION ${spart_version_MAJOR}.${spart_version_MINOR}.${spart_version_PATCH} DESCRIPTION "Kinematics, dynamics and control of spacecraft-manipulator systems" LANGUAGES CXX)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

option(SPART_BUILD_TESTS "Build the GoogleTest suites" ${PROJECT_IS_TOP_LEVEL})
option(SPART_BUILD_EXAMPLES "Build the examples" ${PROJECT_IS_TOP_LEVEL})
option(SPART_BUILD_TOOLS "Build the host tools in src/ (the spart command, spart bench) with spart::io" ${PROJECT_IS_TOP_LEVEL})
# spart::io (URDF and JSON import, src/io): with the tools; in a project that adds spart with
# add_subdirectory, whenever its dependencies are found (nlohmann-json; urdfdom and expat for URDF),
# compiled only when a target of that project links it.
option(SPART_BUILD_IO "Build spart::io when its dependencies are found (always with SPART_BUILD_TOOLS)" ON)
option(SPART_BUILD_FUZZERS "Build the libFuzzer targets in tests/fuzz (clang; the fuzz preset)" OFF)
option(SPART_INSTALL "Generate the install and package-config rules" ${PROJECT_IS_TOP_LEVEL})
# The Python extension (src/python, docs/python.md); pyproject.toml turns it on for `pip install .`.
option(SPART_BUILD_PYTHON "Build the Python extension spart._spart (needs nanobind, spart::io with URDF)" OFF)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# --- header-only core: depends on Eigen alone ---------------------------------------------
add_library(spart INTERFACE)
add_library(spart::spart ALIAS spart)
target_include_directories(spart INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(spart INTERFACE Eigen3::Eigen)
target_compile_features(spart INTERFACE cxx_std_17)

# Warnings for spart's own translation units (tests, tools, examples); not exported.
add_library(spart_warnings INTERFACE)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(spart_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion)
endif()
# Our own Eigen-heavy translation units take GCC 1.3-2.2 GB of heap, most of it template
# instantiations; collecting garbage less often compiles them about 10 % faster for about 20 %
# more memory (docs/testing.md). The code generated is the same.
option(SPART_GCC_FEWER_COLLECTIONS "Compile spart's own targets with GCC's garbage collector run less often" ON)
if(SPART_GCC_FEWER_COLLECTIONS AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(spart_warnings INTERFACE --param=ggc-min-expand=400 --param=ggc-min-heapsize=1048576)
endif()

set(SPART_EXPORT_TARGETS spart)
if(SPART_BUILD_TOOLS OR SPART_BUILD_IO OR SPART_BUILD_PYTHON)
  add_subdirectory(src)
endif()
if(SPART_BUILD_PYTHON)
  add_subdirectory(src/python)
endif()
if(SPART_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(SPART_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SPART_BUILD_FUZZERS)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()

# --- install and package config ------------------------------------------------------------
if(SPART_INSTALL)
  install(DIRECTORY include/spart DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(TARGETS ${SPART_EXPORT_TARGETS} EXPORT spartTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  set(SPART_CONFIG_DIR ${CMAKE_INSTALL_DATADIR}/cmake/spart)
  install(EXPORT spartTargets NAMESPACE spart:: DESTINATION ${SPART_CONFIG_DIR})
  if(TARGET spart_io)
    set(SPART_HAS_IO TRUE)
  else()
    set(SPART_HAS_IO FALSE)
  endif()
  if(NOT DEFINED SPART_WITH_URDF)
    set(SPART_WITH_URDF OFF)
  endif()
  configure_package_config_file(cmake/spartConfig.cmake.in ${PROJECT_BINARY_DIR}/spartConfig.cmake
    INSTALL_DESTINATION ${SPART_CONFIG_DIR})
  # Header-only core: the version file must not pin the architecture.
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/spartConfigVersion.cmake
    COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
  install(FILES ${PROJECT_BINARY_DIR}/spartConfig.cmake ${PROJECT_BINARY_DIR}/spartConfigVersion.cmake
    DESTINATION ${SPART_CONFIG_DIR})
endif()

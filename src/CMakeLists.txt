# Host-side code: may use nlohmann-json, urdfdom, CLI11. Never part of the core.
# With the tools (the top-level build), spart::io and its dependencies are required. As a
# sub-project without them, spart::io is built when nlohmann-json is found, with URDF import when
# urdfdom and expat are too, and skipped with a message otherwise.
if(SPART_BUILD_TOOLS)
  find_package(nlohmann_json 3 REQUIRED)
else()
  find_package(nlohmann_json 3 QUIET)
  if(NOT nlohmann_json_FOUND)
    message(STATUS "spart: nlohmann-json not found (Debian: nlohmann-json3-dev): spart::io is not built")
    return()
  endif()
  if(NOT DEFINED SPART_WITH_URDF)
    find_package(urdfdom CONFIG QUIET)
    find_package(EXPAT QUIET)
    # a normal variable, found anew at each configure (installing urdfdom later turns it on)
    if(urdfdom_FOUND AND EXPAT_FOUND)
      set(SPART_WITH_URDF ON)
    else()
      message(STATUS "spart: urdfdom or expat not found (Debian: liburdfdom-dev libexpat1-dev): spart::io reads JSON only")
      set(SPART_WITH_URDF OFF)
    endif()
  endif()
endif()
# OFF: spart::io reads and writes JSON only (no URDF, no load_model_file, no `spart` command),
# for builds where urdfdom is not available for the target, e.g. the aarch64 test suite.
option(SPART_WITH_URDF "spart::io reads URDF files (urdfdom)" ON)
if(SPART_WITH_URDF)
  find_package(urdfdom CONFIG)
  if(NOT urdfdom_FOUND)
    message(FATAL_ERROR "spart: urdfdom not found (Debian: liburdfdom-dev); or configure with -DSPART_WITH_URDF=OFF (no URDF import) or -DSPART_BUILD_TOOLS=OFF")
  endif()
  # expat checks that a URDF is well-formed XML before urdfdom's lenient parser reads it.
  find_package(EXPAT)
  if(NOT EXPAT_FOUND)
    message(FATAL_ERROR "spart: expat not found (Debian: libexpat1-dev); or configure with -DSPART_WITH_URDF=OFF (no URDF import) or -DSPART_BUILD_TOOLS=OFF")
  endif()
endif()

add_library(spart_io STATIC io/robot_json.cpp io/mass_properties.cpp io/evaluate.cpp io/codegen.cpp)
if(NOT SPART_BUILD_TOOLS)
  set_target_properties(spart_io PROPERTIES EXCLUDE_FROM_ALL ON)  # a sub-project: built when linked
endif()
if(SPART_WITH_URDF)
  target_sources(spart_io PRIVATE io/urdf.cpp io/load.cpp)
  target_link_libraries(spart_io PRIVATE urdfdom::urdfdom_model EXPAT::EXPAT)
endif()
# The loader's model checks run O(n) passes over every body of a file (a 100,000-link chain in
# the tests): at -O1 in Debug builds, so the sanitized suite stays quick (asserts and sanitizers
# stay on; at -O0 that test takes several times longer under AddressSanitizer).
set_source_files_properties(io/mass_properties.cpp io/urdf.cpp PROPERTIES COMPILE_OPTIONS "$<$<CONFIG:Debug>:-O1>")
add_library(spart::io ALIAS spart_io)
set_target_properties(spart_io PROPERTIES EXPORT_NAME io POSITION_INDEPENDENT_CODE ON)
target_include_directories(spart_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/io/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(spart_io PUBLIC spart::spart nlohmann_json::nlohmann_json
  PRIVATE $<BUILD_INTERFACE:spart_warnings>)

if(SPART_INSTALL)
  install(DIRECTORY io/include/spart DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endif()
set(SPART_EXPORT_TARGETS ${SPART_EXPORT_TARGETS} spart_io PARENT_SCOPE)
if(NOT SPART_BUILD_TOOLS)
  return()  # spart::io alone
endif()

# `spart bench` (docs/performance.md): a library the command links.
option(SPART_BUILD_BENCH "Build `spart bench` (needs Google Benchmark)" ON)
if(SPART_WITH_URDF AND SPART_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# The `spart` command line (docs/cli.md): CLI11, a Debian package (libcli11-dev).
find_package(CLI11 2 CONFIG)
if(NOT SPART_WITH_URDF)
  message(STATUS "spart: SPART_WITH_URDF is OFF, the spart command is not built")
elseif(CLI11_FOUND)
  add_executable(spart_cli cli/main.cpp)
  set_target_properties(spart_cli PROPERTIES OUTPUT_NAME spart)
  target_link_libraries(spart_cli PRIVATE spart::io CLI11::CLI11 spart_warnings)
  if(TARGET spart_bench)
    target_link_libraries(spart_cli PRIVATE spart_bench)
    target_compile_definitions(spart_cli PRIVATE SPART_HAVE_BENCH)
  endif()
  if(SPART_INSTALL)
    install(TARGETS spart_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
else()
  message(STATUS "spart: CLI11 not found (Debian: libcli11-dev), the spart command is not built")
endif()

# Host-side code: may use nlohmann-json, urdfdom, CLI11. Never part of the core.
find_package(nlohmann_json 3 REQUIRED)
find_package(urdfdom CONFIG)
if(NOT urdfdom_FOUND)
  message(FATAL_ERROR "spart: urdfdom not found (Debian: liburdfdom-dev); or configure with -DSPART_BUILD_TOOLS=OFF")
endif()

add_library(spart_io STATIC io/robot_json.cpp io/evaluate.cpp io/urdf.cpp io/load.cpp io/codegen.cpp)
add_library(spart::io ALIAS spart_io)
set_target_properties(spart_io PROPERTIES EXPORT_NAME io POSITION_INDEPENDENT_CODE ON)
target_include_directories(spart_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/io/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(spart_io PUBLIC spart::spart nlohmann_json::nlohmann_json
  PRIVATE urdfdom::urdfdom_model $<BUILD_INTERFACE:spart_warnings>)

if(SPART_INSTALL)
  install(DIRECTORY io/include/spart DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endif()
set(SPART_EXPORT_TARGETS ${SPART_EXPORT_TARGETS} spart_io PARENT_SCOPE)

# The `spart` command line (docs/cli.md): CLI11, a Debian package (libcli11-dev).
find_package(CLI11 2 CONFIG)
if(CLI11_FOUND)
  add_executable(spart_cli cli/main.cpp)
  set_target_properties(spart_cli PROPERTIES OUTPUT_NAME spart)
  target_link_libraries(spart_cli PRIVATE spart::io CLI11::CLI11 spart_warnings)
  if(SPART_INSTALL)
    install(TARGETS spart_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
else()
  message(STATUS "spart: CLI11 not found (Debian: libcli11-dev), the spart command is not built")
endif()

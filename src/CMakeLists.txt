# Host-side code: may use nlohmann-json (and later urdfdom, CLI11). Never part of the core.
find_package(nlohmann_json 3 REQUIRED)

add_library(spart_io STATIC io/robot_json.cpp)
add_library(spart::io ALIAS spart_io)
set_target_properties(spart_io PROPERTIES EXPORT_NAME io POSITION_INDEPENDENT_CODE ON)
target_include_directories(spart_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/io/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(spart_io PUBLIC spart::spart nlohmann_json::nlohmann_json PRIVATE $<BUILD_INTERFACE:spart_warnings>)

if(SPART_INSTALL)
  install(DIRECTORY io/include/spart DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endif()
set(SPART_EXPORT_TARGETS ${SPART_EXPORT_TARGETS} spart_io PARENT_SCOPE)

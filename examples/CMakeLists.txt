add_executable(spart-nps-arm-kinematics nps_arm_kinematics.cpp)
target_link_libraries(spart-nps-arm-kinematics PRIVATE spart::spart spart_warnings)

# The NPS floating-simulator plant loop (the main job): a small library the test reuses, and
# the command-line program around it (CLI11, a Debian package: libcli11-dev).
add_library(spart_nps_fss STATIC nps_fss/maneuver.cpp)
target_include_directories(spart_nps_fss PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/nps_fss)
target_link_libraries(spart_nps_fss PUBLIC spart::spart PRIVATE spart_warnings)
# Its 10^4-step loop runs at -O1 in Debug builds, so the sanitized test suite stays quick
# (asserts and sanitizers stay on; -O0 makes the Eigen code ~20x slower).
target_compile_options(spart_nps_fss PRIVATE $<$<CONFIG:Debug>:-O1>)
# The flying-base hold and recovery under an LQR designed from the linearized plant step, against
# computed torque (docs/control.md): a library the test reuses, and its program.
add_library(spart_lqr_recovery STATIC lqr/recovery.cpp)
target_include_directories(spart_lqr_recovery PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lqr)
target_link_libraries(spart_lqr_recovery PUBLIC spart::spart PRIVATE spart_warnings)
target_compile_options(spart_lqr_recovery PRIVATE $<$<CONFIG:Debug>:-O1>)  # as spart_nps_fss
find_package(CLI11 2 CONFIG)
if(CLI11_FOUND)
  add_executable(spart-nps-fss nps_fss/main.cpp)
  target_link_libraries(spart-nps-fss PRIVATE spart_nps_fss CLI11::CLI11 spart_warnings)
  add_executable(spart-lqr lqr/main.cpp)
  target_link_libraries(spart-lqr PRIVATE spart_lqr_recovery CLI11::CLI11 spart_warnings)
else()
  message(STATUS "spart: CLI11 not found (Debian: libcli11-dev), spart-nps-fss, spart-lqr and spart-analysis are not built")
endif()

# The analysis program and the embedded loops' host references: OFF in the sanitizer preset,
# which runs their algorithms in the test suite (CI time; tests/CMakeLists.txt).
option(SPART_BUILD_EXAMPLE_TOOLS "Build spart-analysis, spart-embedded-reference and spart-freertos-reference" ON)

# Workspace and manipulability of the planar exemplary arms (paper Fig. 5-7): CSV for
# examples/analysis/plot.py.
if(CLI11_FOUND AND SPART_BUILD_EXAMPLE_TOOLS)
  add_executable(spart-analysis analysis/main.cpp)
  target_link_libraries(spart-analysis PRIVATE spart::spart CLI11::CLI11 spart_warnings)
endif()

# The embedded images' control loop on the host: the values the Cortex-M images must reproduce
# (examples/embedded, docs/embedded.md); tests/CMakeLists.txt runs it (it checks the tracking).
if(SPART_BUILD_EXAMPLE_TOOLS)
  add_executable(spart-embedded-reference embedded/reference.cpp)
  target_link_libraries(spart-embedded-reference PRIVATE spart::spart spart_warnings)
  # The same for the FreeRTOS images (examples/freertos): the tasks' schedule run in order.
  add_executable(spart-freertos-reference freertos/reference.cpp)
  target_include_directories(spart-freertos-reference PRIVATE embedded)
  target_link_libraries(spart-freertos-reference PRIVATE spart::spart spart_warnings)
endif()

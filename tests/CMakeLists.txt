# Cross builds (e.g. the aarch64 suite, docs/embedded.md): Debian's libgtest-dev is built for
# the host, so GoogleTest is built for the target from Debian's sources (package googletest,
# which libgtest-dev depends on). CTest runs the tests through CMAKE_CROSSCOMPILING_EMULATOR.
if(CMAKE_CROSSCOMPILING)
  set(SPART_GOOGLETEST_SOURCE_DIR /usr/src/googletest CACHE PATH "GoogleTest's sources, built for the target")
  if(NOT EXISTS ${SPART_GOOGLETEST_SOURCE_DIR}/CMakeLists.txt)
    message(FATAL_ERROR "spart: no GoogleTest sources in ${SPART_GOOGLETEST_SOURCE_DIR} (Debian: googletest)")
  endif()
  set(BUILD_GMOCK OFF CACHE BOOL "" FORCE)
  set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
  add_subdirectory(${SPART_GOOGLETEST_SOURCE_DIR} ${CMAKE_BINARY_DIR}/googletest EXCLUDE_FROM_ALL)
else()
  find_package(GTest REQUIRED)
endif()
include(GoogleTest)

add_library(spart_test_support STATIC support/reference.cpp)
target_include_directories(spart_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(spart_test_support PUBLIC spart::spart spart::io GTest::gtest spart_warnings)
target_compile_definitions(spart_test_support PUBLIC
  SPART_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  SPART_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Main suite: one file per header area. The files are compiled in unity groups (CMake's
# UNITY_BUILD, GROUP mode): files of one area instantiate the same algorithms for the same
# model types, and compiling them once per group instead of once per file cuts the suite's
# build time, which is most of CI's time (-DSPART_TEST_UNITY_BUILD=OFF compiles file by file).
option(SPART_TEST_UNITY_BUILD "Compile the test suites (spart_tests, spart_closed_loop_tests) in unity groups" ON)
set(spart_test_sources)
macro(spart_test_group name)
  set_source_files_properties(${ARGN} PROPERTIES UNITY_GROUP ${name})
  list(APPEND spart_test_sources ${ARGN})
endmacro()
spart_test_group(kinematics attitude_test.cpp model/validate_test.cpp model/dh_test.cpp model/body_shape_test.cpp
  kinematics/reference_test.cpp kinematics/independent_test.cpp kinematics/tree_test.cpp
  kinematics/trigonometry_test.cpp
  io/robot_json_test.cpp bench/chain_test.cpp)
# float: the same algorithms in single precision. OFF in the sanitizer preset (the double
# suite runs the same code paths under the sanitizers there; CI time).
option(SPART_TEST_FLOAT "Build the float accuracy tests" ON)
if(SPART_TEST_FLOAT)
  spart_test_group(float kinematics/float_test.cpp dynamics/float_test.cpp)
endif()
spart_test_group(dynamics dynamics/reference_test.cpp dynamics/independent_test.cpp
  dynamics/singular_test.cpp dynamics/solve_6x6_test.cpp dynamics/inverse_inertia_test.cpp
  dynamics/derivatives_test.cpp)
spart_test_group(analysis analysis/manipulability_test.cpp analysis/workspace_test.cpp
  analysis/straight_path_test.cpp)
add_executable(spart_tests ${spart_test_sources})
set_target_properties(spart_tests PROPERTIES UNITY_BUILD ${SPART_TEST_UNITY_BUILD} UNITY_BUILD_MODE GROUP)
target_link_libraries(spart_tests PRIVATE spart_test_support GTest::gtest_main)
target_include_directories(spart_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/bench/include)  # the bench's chains
gtest_discover_tests(spart_tests DISCOVERY_TIMEOUT 60)

# The closed-loop tests (controllers against the plant, the integrator, momentum in free flight)
# run thousands of plant steps each: their own executable, compiled at -O1 in Debug builds like
# the plant loop's library (asserts and sanitizers stay on; at -O0 the Eigen code is some 20
# times slower and these tests took about 170 CPU-s of the sanitized run; docs/testing.md).
set(spart_closed_loop_sources control/controllers_test.cpp control/dynamic_controllers_test.cpp
  simulation/rk4_test.cpp simulation/step_linearization_test.cpp dynamics/conservation_test.cpp)
add_executable(spart_closed_loop_tests ${spart_closed_loop_sources})
set_source_files_properties(${spart_closed_loop_sources} PROPERTIES UNITY_GROUP closed_loop)
set_target_properties(spart_closed_loop_tests PROPERTIES UNITY_BUILD ${SPART_TEST_UNITY_BUILD} UNITY_BUILD_MODE GROUP)
target_link_libraries(spart_closed_loop_tests PRIVATE spart_test_support GTest::gtest_main)
target_compile_options(spart_closed_loop_tests PRIVATE $<$<CONFIG:Debug>:-O1>)
gtest_discover_tests(spart_closed_loop_tests DISCOVERY_TIMEOUT 60)

# sin_cos in a -ffast-math build falls back to std::sin/std::cos (spart/trigonometry.hpp): its
# own small executable, so that the flag reaches no other file.
add_executable(spart_fast_math_test kinematics/trigonometry_fast_math_test.cpp)
target_link_libraries(spart_fast_math_test PRIVATE spart::spart spart_warnings GTest::gtest_main)
target_compile_options(spart_fast_math_test PRIVATE -ffast-math)
gtest_discover_tests(spart_fast_math_test DISCOVERY_TIMEOUT 60)

# The docs' code blocks compile and run: each is copied from the Markdown at configure time.
# OFF in the sanitizer preset (CI time: the snippets call what the suite tests).
option(SPART_TEST_DOC_SNIPPETS "Compile and run the docs' code blocks" ON)
function(spart_doc_snippet markdown output)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${markdown})
  file(READ ${markdown} text)
  string(FIND "${text}" "```cpp\n" begin)
  if(begin EQUAL -1)
    message(FATAL_ERROR "${markdown} has no cpp code block")
  endif()
  math(EXPR begin "${begin} + 7")
  string(SUBSTRING "${text}" ${begin} -1 rest)
  string(FIND "${rest}" "```" end)
  if(end EQUAL -1)
    message(FATAL_ERROR "${markdown}: the cpp code block is not closed")
  endif()
  string(SUBSTRING "${rest}" ${end} -1 after)
  string(FIND "${after}" "```cpp" another)
  if(NOT another EQUAL -1)
    message(FATAL_ERROR "${markdown} has a second cpp code block: test it too (tests/doc_snippets_test.cpp)")
  endif()
  string(SUBSTRING "${rest}" 0 ${end} code)
  file(WRITE ${output}.new "${code}")
  configure_file(${output}.new ${output} COPYONLY)  # touched only when the code changed
endfunction()
if(SPART_TEST_DOC_SNIPPETS)
  set(SPART_SNIPPET_DIR ${CMAKE_CURRENT_BINARY_DIR}/snippets)
  spart_doc_snippet(${PROJECT_SOURCE_DIR}/docs/control.md ${SPART_SNIPPET_DIR}/control_md_snippet.inc)
  spart_doc_snippet(${PROJECT_SOURCE_DIR}/docs/simulation.md ${SPART_SNIPPET_DIR}/simulation_md_snippet.inc)
  spart_doc_snippet(${PROJECT_SOURCE_DIR}/docs/analysis.md ${SPART_SNIPPET_DIR}/analysis_md_snippet.inc)
  add_executable(spart_doc_snippets_test doc_snippets_test.cpp)
  target_include_directories(spart_doc_snippets_test PRIVATE ${SPART_SNIPPET_DIR})
  target_link_libraries(spart_doc_snippets_test PRIVATE spart::spart spart_warnings GTest::gtest_main)
  gtest_discover_tests(spart_doc_snippets_test DISCOVERY_TIMEOUT 60)
endif()

# The core's constraints: no heap allocation in any call, and no exceptions or RTTI needed.
# Both are properties of the code, not of the compiler, the optimization level or the target
# (Eigen picks its temporaries at compile time), and their translation units instantiate every
# algorithm and controller: CI builds them once, in the sanitizer preset (clang, whose front end
# compiles them about three times faster than GCC's), where they also run under AddressSanitizer
# and UBSan; the release and aarch64 presets turn them off (SPART_TEST_CONSTRAINTS=OFF). The
# Cortex-M images are built with -fno-exceptions -fno-rtti and checked for heap symbols as well.
option(SPART_TEST_CONSTRAINTS "Build the no-allocation and no-exceptions tests" ON)
if(SPART_TEST_CONSTRAINTS)
  # No heap allocation in any call: its own executable, because it replaces the
  # global operator new and routes Eigen's assertions (EIGEN_RUNTIME_NO_MALLOC) to a counter.
  # One file per model type, so the two cores share its long compile.
  add_executable(spart_no_allocation_test no_allocation/guard.cpp no_allocation/fixed_size_test.cpp
    no_allocation/float_test.cpp no_allocation/runtime_sized_test.cpp)
  target_include_directories(spart_no_allocation_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  # spart::io only for the test-support headers' include paths: no io code is linked in
  target_link_libraries(spart_no_allocation_test PRIVATE spart::spart spart::io spart_warnings GTest::gtest_main)
  gtest_discover_tests(spart_no_allocation_test DISCOVERY_TIMEOUT 60)

  # The core compiles and runs without exceptions and RTTI.
  add_executable(spart_no_exceptions_test no_exceptions_test.cpp)
  target_link_libraries(spart_no_exceptions_test PRIVATE spart::spart spart_warnings)
  target_compile_options(spart_no_exceptions_test PRIVATE -fno-exceptions -fno-rtti)
  add_test(NAME spart_no_exceptions_test COMMAND spart_no_exceptions_test)
endif()

# Consumers: find_package(spart CONFIG) from an install prefix, and add_subdirectory. A host
# test (it configures and builds a project with the host's packages): not in cross builds.
if(NOT CMAKE_CROSSCOMPILING AND SPART_WITH_URDF)
  add_test(NAME spart_package_consumer
    COMMAND ${CMAKE_COMMAND}
      -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBUILD_DIR=${PROJECT_BINARY_DIR}
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer -DGENERATOR=${CMAKE_GENERATOR}
      -DCXX=${CMAKE_CXX_COMPILER}
      "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}" "-DLINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
      -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)
  set_tests_properties(spart_package_consumer PROPERTIES COST 1000)  # it builds a project: start it first
endif()

# The main job (examples/nps_fss): its default maneuver keeps its stated bounds, and the
# program runs, writes its log and refuses bad options with exit status 2.
if(TARGET spart_nps_fss)
  add_executable(spart_nps_fss_test examples/nps_fss_test.cpp)
  target_link_libraries(spart_nps_fss_test PRIVATE spart_nps_fss spart_warnings GTest::gtest_main)
  gtest_discover_tests(spart_nps_fss_test DISCOVERY_TIMEOUT 60)
endif()
# The LQR example (examples/lqr): its design and the default recovery keep their stated bounds.
if(TARGET spart_lqr_recovery)
  add_executable(spart_lqr_recovery_test examples/lqr_test.cpp)
  target_link_libraries(spart_lqr_recovery_test PRIVATE spart_lqr_recovery spart_warnings GTest::gtest_main)
  gtest_discover_tests(spart_lqr_recovery_test DISCOVERY_TIMEOUT 60)
endif()
# A run of an example program: its exit status, output and CSV log (examples/expect_run.cmake).
#   spart_program_test(name target exit "args" "expected output" [HEADER regex] [MIN_LINES n])
function(spart_program_test name target exit args output)
  cmake_parse_arguments(PARSE_ARGV 5 run "" "HEADER;MIN_LINES" "")
  set(extra)
  if(DEFINED run_HEADER)
    list(APPEND extra "-DHEADER=${run_HEADER}")
  endif()
  if(DEFINED run_MIN_LINES)
    list(APPEND extra "-DMIN_LINES=${run_MIN_LINES}")
  endif()
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND} "-DEMULATOR=${CMAKE_CROSSCOMPILING_EMULATOR}"
      -DPROGRAM=$<TARGET_FILE:${target}> -DEXIT=${exit}
      -DLOG=${CMAKE_CURRENT_BINARY_DIR}/${name}.csv "-DARGS=${args}" "-DOUTPUT=${output}" ${extra}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/examples/expect_run.cmake)
endfunction()

if(TARGET spart-nps-fss)
  spart_program_test(spart_nps_fss_program spart-nps-fss 0 "--duration;3;--path-time;2" "momentum drift")
  spart_program_test(spart_nps_fss_program_rejects_bad_rates spart-nps-fss 2 "--control-rate;300" "whole multiple")
  spart_program_test(spart_nps_fss_program_rejects_bad_command_line spart-nps-fss 2 "--no-such-option" "no-such-option")
endif()
if(TARGET spart-lqr)
  spart_program_test(spart_lqr_program spart-lqr 0 "--duration;3" "settling time" HEADER "^time,controller,base_x,")
  spart_program_test(spart_lqr_program_rejects_bad_rates spart-lqr 2 "--control-rate;300" "whole multiple")
  spart_program_test(spart_lqr_program_rejects_unknown_controller spart-lqr 2 "--controller;pid" "controller")
endif()

# The analysis program (examples/analysis): each subcommand writes its CSV and summary; a bad
# joint count exits 2.
if(TARGET spart-embedded-reference)  # the embedded control loop on the host tracks its path
  add_test(NAME spart_embedded_reference COMMAND spart-embedded-reference)
endif()
if(TARGET spart-freertos-reference)  # so does the FreeRTOS images' schedule, run in order
  add_test(NAME spart_freertos_reference COMMAND spart-freertos-reference)
endif()

if(TARGET spart-analysis)
  # small runs: the sanitizer build runs them at -O0
  spart_program_test(spart_analysis_workspace spart-analysis 0 "workspace;--links;2;--samples;61;--cell;0.02"
    "area" HEADER "^x,y,km,boundary$" MIN_LINES 500)
  spart_program_test(spart_analysis_straight_paths spart-analysis 0 "straight-paths;--directions;3"
    "0 off path, 0 distance, 0 failed" HEADER "^direction,s,x,y," MIN_LINES 50)
  spart_program_test(spart_analysis_manipulability spart-analysis 0 "manipulability;--links;3;--floating"
    "kinematic  semi-axes" HEADER "^kind,x,y$" MIN_LINES 200)
  spart_program_test(spart_analysis_rejects_wrong_joint_count spart-analysis 2 "manipulability;--links;2;--joints;1"
    "needs 2 values")
  spart_program_test(spart_analysis_rejects_huge_grid spart-analysis 2 "workspace;--links;4;--samples;1000"
    "at most 1e9 samples")
endif()

# The `spart` command line (src/cli): eval against every SPART reference file, info, errors.
# URDF import (spart::io with urdfdom); console_bridge for the log-handler check.
# Not built without URDF support (SPART_WITH_URDF=OFF, as in the aarch64 suite).
if(SPART_WITH_URDF)
  find_package(urdfdom CONFIG REQUIRED)
  add_executable(spart_urdf_test io/urdf_test.cpp)
  target_link_libraries(spart_urdf_test PRIVATE spart_test_support console_bridge::console_bridge GTest::gtest_main)
  # COST: CTest starts the costliest tests first, so that the longest (a 100,000-link chain,
  # among the slowest under the sanitizers) runs beside the others instead of after them.
  gtest_discover_tests(spart_urdf_test DISCOVERY_TIMEOUT 60 PROPERTIES COST 100)
endif()

if(TARGET spart_cli)
  # `spart codegen` at build time on every model in tests/data/models; the test compiles the
  # headers and compares them with the runtime-loaded models.
  set(generated_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
  file(GLOB codegen_models CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/data/models/*.urdf)
  set(generated_headers)
  set(generated_list "// Generated by tests/CMakeLists.txt: one entry per model in tests/data/models.\n")
  string(APPEND generated_list "#define SPART_GENERATED_MODELS \\\n")
  # Simple_Spacecraft has no moving joint: spart codegen refuses it (the fixed-size algorithms
  # need N >= 1; the CLI test checks the message).
  list(FILTER codegen_models EXCLUDE REGEX "Simple_Spacecraft")
  foreach(model ${codegen_models})
    get_filename_component(stem ${model} NAME_WE)
    string(MAKE_C_IDENTIFIER "urdf_${stem}" id)
    add_custom_command(OUTPUT ${generated_dir}/${id}.hpp
      COMMAND spart_cli codegen ${model} --name ${id} -o ${generated_dir}/${id}.hpp --quiet
      DEPENDS spart_cli ${model} VERBATIM)
    list(APPEND generated_headers ${generated_dir}/${id}.hpp)
    string(PREPEND generated_list "#include \"${id}.hpp\"\n")
    string(APPEND generated_list "  SPART_GENERATED(${id}, \"${stem}\") \\\n")
  endforeach()
  string(APPEND generated_list "\n")
  file(MAKE_DIRECTORY ${generated_dir})
  file(WRITE ${generated_dir}/generated_models.inc.new "${generated_list}")
  configure_file(${generated_dir}/generated_models.inc.new ${generated_dir}/generated_models.inc COPYONLY)
  add_custom_target(spart_generated_models DEPENDS ${generated_headers})
  # Every quantity from the fixed-size algorithms on each generated model: one translation unit
  # per model (they compile in parallel). Release only (debug-asan sets it OFF): the sanitizers
  # see the fixed-size algorithms in the main suite, and these instantiations are slow to build.
  # Every model's header is compiled and checked bit-identical above; the quantities (~25 s of
  # compile each) on three that cover the shapes: a serial arm, a tree with fixed joints, two
  # arms on one base.
  option(SPART_TEST_CODEGEN_QUANTITIES "Check every quantity of generated models" ON)
  set(SPART_TEST_CODEGEN_QUANTITY_MODELS kuka_iiwa ManiSat_2Arm_2_2_Fixed 2_iiwa_base CACHE STRING
    "Models of tests/data/models whose generated header is checked quantity by quantity")
  set(quantity_sources)
  if(SPART_TEST_CODEGEN_QUANTITIES)
    foreach(stem ${SPART_TEST_CODEGEN_QUANTITY_MODELS})
      if(NOT ${CMAKE_CURRENT_SOURCE_DIR}/data/models/${stem}.urdf IN_LIST codegen_models)
        message(FATAL_ERROR "SPART_TEST_CODEGEN_QUANTITY_MODELS: ${stem} is not a generated model of tests/data/models")
      endif()
      string(MAKE_C_IDENTIFIER "urdf_${stem}" id)
      set(source ${generated_dir}/codegen_quantities_${id}.cpp)
      file(WRITE ${source}.new "// Generated by tests/CMakeLists.txt.\n#include \"io/codegen_support.hpp\"\n#include \"${id}.hpp\"\n\n"
        "TEST(Codegen, ${id}_FixedSizeAlgorithmsMatchRuntimeSized) {\n"
        "  spart::test::codegen::check_quantities(\"${stem}\", ${id}::make_model());\n}\n")
      configure_file(${source}.new ${source} COPYONLY)
      list(APPEND quantity_sources ${source})
    endforeach()
  endif()
  add_executable(spart_codegen_test io/codegen_test.cpp ${quantity_sources})
  target_include_directories(spart_codegen_test PRIVATE ${generated_dir})
  target_link_libraries(spart_codegen_test PRIVATE spart_test_support GTest::gtest_main)
  add_dependencies(spart_codegen_test spart_generated_models)
  gtest_discover_tests(spart_codegen_test DISCOVERY_TIMEOUT 60)

  add_executable(spart_cli_test cli/spart_cli_test.cpp)
  target_link_libraries(spart_cli_test PRIVATE spart_test_support GTest::gtest_main)
  target_compile_definitions(spart_cli_test PRIVATE SPART_CLI="$<TARGET_FILE:spart_cli>"
    SPART_PACKAGE_VERSION="${PROJECT_VERSION}"
    $<$<TARGET_EXISTS:spart_bench>:SPART_HAVE_BENCH>)
  add_dependencies(spart_cli_test spart_cli)
  gtest_discover_tests(spart_cli_test DISCOVERY_TIMEOUT 60)
endif()

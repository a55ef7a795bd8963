# libFuzzer target for the URDF loader (clang only: configure with the `fuzz` preset).
#   cmake --preset fuzz && cmake --build --preset fuzz && ctest --preset fuzz
# CTest runs it for a bounded time (SPART_FUZZ_SECONDS) on a seed corpus made of the models in
# tests/data/models and the small seeds here; new inputs it finds go to the build tree only.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "spart: the fuzzers need clang with libFuzzer (Debian: clang libclang-rt-14-dev); "
                      "configure with the `fuzz` preset")
endif()
set(SPART_FUZZ_SECONDS 30 CACHE STRING "How long CTest runs each fuzzer")

# The loader's sources only (spart::io's evaluation code is not needed here and is slow to build
# with the sanitizers).
find_package(urdfdom CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(EXPAT REQUIRED)
set(io ${PROJECT_SOURCE_DIR}/src/io)
add_executable(spart_fuzz_urdf urdf_fuzz.cpp ${io}/urdf.cpp ${io}/robot_json.cpp ${io}/mass_properties.cpp ${io}/codegen.cpp)
target_include_directories(spart_fuzz_urdf PRIVATE ${io}/include)
target_link_libraries(spart_fuzz_urdf PRIVATE spart::spart nlohmann_json::nlohmann_json urdfdom::urdfdom_model EXPAT::EXPAT
  spart_warnings)
target_compile_options(spart_fuzz_urdf PRIVATE -fsanitize=fuzzer)
target_link_options(spart_fuzz_urdf PRIVATE -fsanitize=fuzzer)

# The inputs it keeps (those that reached new code) go to SPART_FUZZ_CORPUS; scripts/test keeps
# them in the user's cache folder, so that each run starts where the last one stopped instead of
# spending its seconds finding the same inputs again.
set(SPART_FUZZ_CORPUS ${CMAKE_CURRENT_BINARY_DIR}/corpus CACHE PATH "Folder of the inputs the fuzzer keeps")
set(corpus ${SPART_FUZZ_CORPUS})
file(MAKE_DIRECTORY ${corpus})
add_test(NAME spart_fuzz_urdf
  COMMAND spart_fuzz_urdf -max_total_time=${SPART_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048 -max_len=65536
          -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/
          -dict=${CMAKE_CURRENT_SOURCE_DIR}/urdf.dict -print_final_stats=1
          ${corpus} ${CMAKE_CURRENT_SOURCE_DIR}/seeds ${PROJECT_SOURCE_DIR}/tests/data/models)
set_tests_properties(spart_fuzz_urdf PROPERTIES TIMEOUT 600)

# Pinocchio's headers for `spart bench` (SPART_BENCH_PINOCCHIO=ON): header-only use, so its
# algorithms are compiled with spart's flags and spart's Eigen. SPART_PINOCCHIO_PREFIX is an
# install prefix with include/pinocchio and Boost's headers: PyPI `pin` (cmeel) puts them in
# <venv>/lib/python3.X/site-packages/cmeel.prefix (scripts/bench sets this up), a system install
# in /usr or /opt/openrobots.
set(SPART_PINOCCHIO_PREFIX "" CACHE PATH "Prefix of Pinocchio's headers (e.g. a pin venv's cmeel.prefix)")
find_path(SPART_PINOCCHIO_INCLUDE_DIR pinocchio/config.hpp
  HINTS ${SPART_PINOCCHIO_PREFIX}/include /opt/openrobots/include NO_CACHE)
if(NOT SPART_PINOCCHIO_INCLUDE_DIR)
  message(FATAL_ERROR "spart: SPART_BENCH_PINOCCHIO is ON but no pinocchio/config.hpp under "
    "SPART_PINOCCHIO_PREFIX='${SPART_PINOCCHIO_PREFIX}' (scripts/bench installs PyPI pin and sets it)")
endif()
if(NOT EXISTS ${SPART_PINOCCHIO_INCLUDE_DIR}/boost/version.hpp AND NOT EXISTS /usr/include/boost/version.hpp)
  message(FATAL_ERROR "spart: Pinocchio needs Boost's headers: none beside ${SPART_PINOCCHIO_INCLUDE_DIR} or in /usr/include")
endif()
file(STRINGS ${SPART_PINOCCHIO_INCLUDE_DIR}/pinocchio/config.hpp version_line REGEX "define PINOCCHIO_VERSION \"")
message(STATUS "spart bench: Pinocchio from ${SPART_PINOCCHIO_INCLUDE_DIR} (${version_line})")
add_library(spart_pinocchio_headers INTERFACE)
target_include_directories(spart_pinocchio_headers SYSTEM INTERFACE ${SPART_PINOCCHIO_INCLUDE_DIR})
# what Pinocchio's own package config sets for header-only use (its pinocchio_headers target)
target_compile_definitions(spart_pinocchio_headers INTERFACE BOOST_MPL_LIMIT_LIST_SIZE=30
  BOOST_MPL_LIMIT_VECTOR_SIZE=30 BOOST_MPL_CFG_NO_PREPROCESSED_HEADERS BOOST_FUSION_INVOKE_MAX_ARITY=12)

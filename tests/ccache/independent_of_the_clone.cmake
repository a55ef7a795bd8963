# The compiler cache serves one clone's objects to another only when no translation unit depends
# on where the clone is (docs/testing.md, "The compiler cache"). Fails, naming the objects, when a
# compile's defines or flags in BUILD_NINJA name SOURCE_DIR (the clone; build folders are inside
# it), except those of the two files made to hold the clone's paths, or when a generated unity
# group under UNITY_DIR includes a member by an absolute path.
#   cmake -DBUILD_NINJA=... -DSOURCE_DIR=... [-DUNITY_DIR=...] -P independent_of_the_clone.cmake
cmake_minimum_required(VERSION 3.25)  # policies of a script run with -P
foreach(var BUILD_NINJA SOURCE_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "independent_of_the_clone.cmake: give -D${var}=...")
  endif()
endforeach()
if(NOT EXISTS ${BUILD_NINJA})
  message(FATAL_ERROR "no ${BUILD_NINJA}")
endif()
set(allowed "tests/support/paths\\.cpp$|tests/cli/program_path\\.cpp$")

# One list element per line: the characters CMake's lists treat specially (; [ ]) replaced first.
file(READ ${BUILD_NINJA} text)
string(REGEX REPLACE "[][;]" "_" text "${text}")
string(REPLACE "\n" ";" lines "${text}")
list(FILTER lines INCLUDE REGEX "^build |^  (DEFINES|FLAGS) = ")
set(compile "")
set(offenders)
set(compiles 0)
foreach(line IN LISTS lines)
  if(line MATCHES "^build ([^:]+): C(XX)?_COMPILER[^ ]* ([^ ]+)")
    set(compile "${CMAKE_MATCH_1}")
    set(source "${CMAKE_MATCH_3}")
    math(EXPR compiles "${compiles} + 1")
  elseif(line MATCHES "^build ")
    set(compile "")
  elseif(NOT compile STREQUAL "" AND NOT source MATCHES "${allowed}")
    string(FIND "${line}" "${SOURCE_DIR}" at)
    if(NOT at EQUAL -1)
      list(APPEND offenders "${compile}")
    endif()
  endif()
endforeach()
if(compiles EQUAL 0)
  message(FATAL_ERROR "${BUILD_NINJA} has no compile statements: not a Ninja build file of C or C++")
endif()

if(DEFINED UNITY_DIR)
  file(GLOB groups ${UNITY_DIR}/*.cpp)
  foreach(group IN LISTS groups)
    file(STRINGS ${group} absolute REGEX "^#include \"/")
    if(absolute)
      list(APPEND offenders "${group} (includes ${absolute})")
    endif()
  endforeach()
endif()

if(offenders)
  list(REMOVE_DUPLICATES offenders)
  list(JOIN offenders "\n  " text)
  message(FATAL_ERROR "these compiles name the clone's folder ${SOURCE_DIR}, so no other clone "
                      "can reuse their cached objects:\n  ${text}")
endif()
message(STATUS "${compiles} compiles; none names the clone's folder outside the files made to hold its paths")

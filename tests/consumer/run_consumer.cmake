# Install spart into a scratch prefix, then build and run a consumer both ways, with the
# same compiler flags as the build under test (sanitizer builds need them at link time).
file(REMOVE_RECURSE ${WORK_DIR})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix
  RESULT_VARIABLE rc OUTPUT_QUIET)
if(rc)
  message(FATAL_ERROR "cmake --install failed")
endif()
foreach(mode package subdirectory)
  execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/consumer -B ${WORK_DIR}/${mode}
      -G ${GENERATOR} -DCMAKE_CXX_COMPILER=${CXX} -DMODE=${mode} -DSPART_SOURCE=${SOURCE_DIR} -DEXPECT_IO=ON
      "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${LINKER_FLAGS}"
      -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix
    RESULT_VARIABLE rc)
  if(rc)
    message(FATAL_ERROR "configuring the ${mode} consumer failed")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK_DIR}/${mode} RESULT_VARIABLE rc)
  if(rc)
    message(FATAL_ERROR "building the ${mode} consumer failed")
  endif()
  execute_process(COMMAND ${WORK_DIR}/${mode}/consumer RESULT_VARIABLE rc)
  if(rc)
    message(FATAL_ERROR "the ${mode} consumer returned ${rc}")
  endif()
endforeach()

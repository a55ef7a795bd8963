# spart._spart, the Python extension (docs/python.md): nanobind bindings of the headers and of
# spart::io, for runtime-sized models in double. Built by `pip install .` (pyproject.toml).
if(NOT TARGET spart_io OR NOT SPART_WITH_URDF)
  message(FATAL_ERROR "spart: the Python extension needs spart::io with URDF import (Debian: nlohmann-json3-dev liburdfdom-dev libexpat1-dev)")
endif()
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
if(NOT nanobind_DIR)
  execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
    OUTPUT_VARIABLE nanobind_DIR OUTPUT_STRIP_TRAILING_WHITESPACE)
endif()
find_package(nanobind 3.1 CONFIG REQUIRED)
# numpy's headers: inputs are read from numpy's array struct in place (src/python/module.cpp).
execute_process(COMMAND "${Python_EXECUTABLE}" -c "import numpy; print(numpy.get_include())"
  OUTPUT_VARIABLE spart_numpy_include OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE spart_numpy_found)
if(NOT spart_numpy_found EQUAL 0 OR NOT EXISTS "${spart_numpy_include}/numpy/ndarraytypes.h")
  message(FATAL_ERROR "spart: the Python extension needs numpy's headers (pip install numpy) for ${Python_EXECUTABLE}")
endif()

# NOMINSIZE: nanobind would compile for size (-Os); the algorithms are the reason for the module.
nanobind_add_module(_spart NB_STATIC NOMINSIZE NB_SUPPRESS_WARNINGS
  module.cpp model.cpp kinematics.cpp dynamics.cpp simulation.cpp batch.cpp compat.cpp control.cpp analysis.cpp)
target_link_libraries(_spart PRIVATE spart::io spart_warnings)
target_include_directories(_spart SYSTEM PRIVATE ${spart_numpy_include})
# Count the module's own heap calls (tests/python/test_no_allocation.py): GNU ld and lld route
# them through counters in module.cpp. Elsewhere the count is not offered and the test skips.
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  target_compile_definitions(_spart PRIVATE SPART_COUNT_HEAP_CALLS)
  foreach(symbol malloc calloc realloc posix_memalign _Znwm _Znam _ZnwmSt11align_val_t)
    target_link_options(_spart PRIVATE "LINKER:--wrap=${symbol}")
  endforeach()
endif()
# Beside an empty package file, so that the stub generator imports it as spart._spart.
set(stage ${CMAKE_CURRENT_BINARY_DIR}/stage)
file(WRITE ${stage}/spart/__init__.py "")
set_target_properties(_spart PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${stage}/spart)
nanobind_add_stub(_spart_stub MODULE spart._spart OUTPUT ${stage}/spart/_spart.pyi
  PYTHON_PATH ${stage} MARKER_FILE ${stage}/spart/py.typed DEPENDS _spart)

install(TARGETS _spart LIBRARY DESTINATION spart)
install(FILES ${stage}/spart/_spart.pyi ${stage}/spart/py.typed DESTINATION spart)
# The model `python -m spart.bench` times beside chain7 (tests/data/README.md: its origin, BSD-3-Clause).
install(FILES ${PROJECT_SOURCE_DIR}/tests/data/models/kuka_iiwa.urdf DESTINATION spart/models)

# The Python package: build/python/safevln/ holds __init__.py and the _safevln extension, so
# `PYTHONPATH=build/python python3 -c "import safevln"` works after the build. It is built for
# Debian's /usr/bin/python3 (where python3-numpy and python3-torch live) unless
# Python_EXECUTABLE says otherwise, and skipped with a note when pybind11 or the Python headers
# are missing.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python COMPONENTS Interpreter Development.Module QUIET)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG QUIET)
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(STATUS "safevln Python package: skipped (needs pybind11-dev and python3-dev)")
  return()
endif()

set(SAFEVLN_PYTHON_DIR ${PROJECT_BINARY_DIR}/python/safevln)
pybind11_add_module(_safevln MODULE NO_EXTRAS src/module.cc src/numpy_views.cc src/bind_safety.cc
                    src/bind_sim.cc src/bind_env.cc src/bind_data.cc src/bind_nn.cc)
target_compile_options(_safevln PRIVATE ${SAFEVLN_WARNINGS})
target_link_libraries(_safevln PRIVATE safevln_eval safevln_safety safevln_nn)
safevln_needs_torch_backend(_safevln safevln_nn)
# libsafevln_nn.so (and the torch backend it loads beside itself) from the build tree.
set_target_properties(_safevln PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${SAFEVLN_PYTHON_DIR}
                                          BUILD_RPATH ${PROJECT_BINARY_DIR}/lib)
add_custom_command(
  TARGET _safevln POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/safevln/__init__.py
          ${SAFEVLN_PYTHON_DIR}/__init__.py)
set(SAFEVLN_PYTHON ${Python_EXECUTABLE} PARENT_SCOPE)

if(SAFEVLN_BUILD_TESTS)
  add_test(NAME python_tests
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_tests PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;SAFEVLN_BIN=${PROJECT_BINARY_DIR}/bin/safevln;SAFEVLN_SOURCE_DIR=${PROJECT_SOURCE_DIR};SAFEVLN_SHARED_DATA=${PROJECT_SOURCE_DIR}/../shared/data"
    TIMEOUT 900)
endif()

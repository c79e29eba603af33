cmake_minimum_required(VERSION 3.18)
project(safevln VERSION 0.1.0 LANGUAGES CXX C)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(SAFEVLN_BUILD_TESTS "Build the unit tests" ON)
option(SAFEVLN_BUILD_BENCH "Build the Google Benchmark binaries" ON)
option(SAFEVLN_WITH_TORCH "Build the LibTorch modules (nn and the learning parts)" ON)

option(SAFEVLN_SANITIZE "Instrument every target with AddressSanitizer + UBSan (scripts/test --sanitize)" OFF)
option(SAFEVLN_FUZZ "Add the libFuzzer harnesses in fuzz/; clang only, implies SAFEVLN_SANITIZE (scripts/fuzz)" OFF)

# Warnings apply to our targets only (third-party headers are included as SYSTEM).
set(SAFEVLN_WARNINGS -Wall -Wextra -Wpedantic -Wshadow=local -Wno-unused-parameter)
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  set(SAFEVLN_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wno-unused-parameter)  # no =local
endif()

# Sanitizer trees: any UBSan report is fatal, like an ASan one.
if(SAFEVLN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SAFEVLN_FUZZ needs clang (CC=clang CXX=clang++) for libFuzzer")
  endif()
  set(SAFEVLN_SANITIZE ON)
  # Coverage instrumentation for the libraries; only the fuzz/ executables link libFuzzer.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(SAFEVLN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  # Sanitizer trees carry debug line tables, and ccache would then key every object on the
  # build directory: clones elsewhere (CI) could not share the cache.
  if(CCACHE_PROGRAM)
    set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_NOHASHDIR=1 ${CCACHE_PROGRAM})
  endif()
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 REQUIRED NO_MODULE)
find_package(nlohmann_json REQUIRED)
find_package(ZLIB REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)

# Each module is one target `safevln_<module>`; dependencies point down this list.
set(SAFEVLN_MODULES core cluster scene render navmesh sim sensors safety grid data nn agent eval)

function(safevln_module name)
  cmake_parse_arguments(M "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(safevln_${name} ${M_SOURCES})
  target_include_directories(safevln_${name} PUBLIC ${PROJECT_SOURCE_DIR}/include)
  target_compile_options(safevln_${name} PRIVATE ${SAFEVLN_WARNINGS})
  target_link_libraries(safevln_${name} PUBLIC ${M_DEPS} PRIVATE ${M_PRIVATE_DEPS})
endfunction()

# safevln_needs_torch_backend(<target> <deps>...): a target linking nn (or agent/eval, which
# use it) may run a network, so building it builds libsafevln_nn_torch.so, which safevln_nn
# loads at run time (no link dependency carries that).
function(safevln_needs_torch_backend target)
  foreach(dep ${ARGN})
    if(dep MATCHES "^safevln_(nn|agent|eval)$" AND TARGET safevln_nn_torch)
      add_dependencies(${target} safevln_nn_torch)
      return()
    endif()
  endforeach()
endfunction()

if(SAFEVLN_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # safevln_test(<name> SOURCES ... DEPS ... [LABELS slow])
  function(safevln_test name)
    cmake_parse_arguments(T "" "" "SOURCES;DEPS;LABELS" ${ARGN})
    add_executable(${name} ${T_SOURCES})
    target_compile_options(${name} PRIVATE ${SAFEVLN_WARNINGS})
    target_link_libraries(${name} PRIVATE ${T_DEPS} GTest::gtest GTest::gmock GTest::gtest_main)
    safevln_needs_torch_backend(${name} ${T_DEPS})
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
    target_compile_definitions(${name} PRIVATE
      SAFEVLN_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data"
      SAFEVLN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    if(NOT T_LABELS)
      set(T_LABELS fast)
    endif()
    gtest_discover_tests(${name} PROPERTIES LABELS "${T_LABELS}" DISCOVERY_TIMEOUT 60)
  endfunction()
endif()

# Developers may leave modules out of a build tree (e.g. -DSAFEVLN_SKIP_MODULES=nn).
set(SAFEVLN_SKIP_MODULES "" CACHE STRING "Modules not to build (semicolon-separated)")
list(REMOVE_ITEM SAFEVLN_MODULES ${SAFEVLN_SKIP_MODULES})
foreach(m ${SAFEVLN_MODULES})
  if(EXISTS ${PROJECT_SOURCE_DIR}/src/${m}/CMakeLists.txt)
    add_subdirectory(src/${m})
  endif()
endforeach()

add_subdirectory(apps/safevln)
if(TARGET safevln_safety)
  add_subdirectory(examples/cpp)
endif()

if(SAFEVLN_BUILD_TESTS)
  foreach(m ${SAFEVLN_MODULES})
    if(EXISTS ${PROJECT_SOURCE_DIR}/tests/${m}/CMakeLists.txt)
      add_subdirectory(tests/${m})
    endif()
  endforeach()
endif()

if(SAFEVLN_BUILD_TESTS)
  add_subdirectory(tests/cli)
endif()

# The Python package needs the whole stack; a sanitizer tree leaves it out (an instrumented
# extension would need the sanitizer runtime preloaded into the interpreter).
option(SAFEVLN_BUILD_PYTHON "Build the Python package (pybind11) in build/python" ON)
if(SAFEVLN_BUILD_PYTHON AND NOT SAFEVLN_SANITIZE AND TARGET safevln_eval AND TARGET safevln_nn)
  add_subdirectory(python)
endif()

if(SAFEVLN_FUZZ)
  add_subdirectory(fuzz)
endif()

if(SAFEVLN_BUILD_BENCH AND EXISTS ${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()

# One Google Benchmark binary per file: bench/bench_<name>.cc -> bench_<name>, linked with every
# module target that exists (benchmarks are leaf executables; dependency direction is irrelevant).
find_package(benchmark REQUIRED)
file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cc)
foreach(src ${BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE ${SAFEVLN_WARNINGS})
  target_compile_definitions(${name} PRIVATE
    SAFEVLN_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
  target_link_libraries(${name} PRIVATE benchmark::benchmark benchmark::benchmark_main)
  if(TARGET safevln_nn_torch)
    add_dependencies(${name} safevln_nn_torch)  # loaded at run time by safevln_nn
  endif()
  foreach(m ${SAFEVLN_MODULES})
    if(TARGET safevln_${m})
      target_link_libraries(${name} PRIVATE safevln_${m})
    endif()
  endforeach()
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endforeach()

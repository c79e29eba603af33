# Data-parallel training across two MPI ranks (OpenMPI is not instrumented: no sanitizer tree).
if(SAFEVLN_SANITIZE OR NOT TARGET safevln_nn)
  return()
endif()
find_program(SAFEVLN_MPIRUN mpirun)
if(NOT SAFEVLN_MPIRUN)
  return()
endif()
add_executable(data_parallel_test data_parallel_test.cc)
target_compile_options(data_parallel_test PRIVATE ${SAFEVLN_WARNINGS})
target_link_libraries(data_parallel_test PRIVATE safevln_cluster safevln_nn GTest::gtest
                                                 GTest::gtest_main)
safevln_needs_torch_backend(data_parallel_test safevln_nn)
add_test(NAME data_parallel_mpi
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpirun2.sh $<TARGET_FILE:data_parallel_test>)
set_tests_properties(data_parallel_mpi PROPERTIES LABELS fast TIMEOUT 300)

# safevln_cli_test(<script stem> <label>): tests/cli/<stem>_test.sh run as ctest cli_<stem>
# with the safevln binary and the shared data directory as its arguments.
function(safevln_cli_test stem label)
  add_test(NAME cli_${stem}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/${stem}_test.sh $<TARGET_FILE:safevln>
                   ${PROJECT_SOURCE_DIR}/../shared/data)
  set_tests_properties(cli_${stem} PROPERTIES LABELS ${label})
endfunction()

safevln_cli_test(bad_input fast)
safevln_cli_test(lidar_waypoints fast)
safevln_cli_test(readers fast)
safevln_cli_test(consistency fast)
safevln_cli_test(flags fast)
safevln_cli_test(outputs slow)
safevln_cli_test(resume slow)
safevln_cli_test(check_retrain fast)
safevln_cli_test(start_here slow)
safevln_cli_test(torch_loading fast)
safevln_cli_test(figures slow)
safevln_cli_test(help fast)
safevln_cli_test(run_files slow)
safevln_cli_test(shipped_models slow)
safevln_cli_test(experiments slow)
if(TARGET safevln_cluster AND NOT SAFEVLN_SANITIZE)  # OpenMPI is not instrumented
  find_program(SAFEVLN_MPIRUN mpirun)
  if(SAFEVLN_MPIRUN)
    safevln_cli_test(mpi slow)
  endif()
endif()

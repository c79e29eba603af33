# Examples for users: built with the project, run by the tests.
add_executable(own_agent own_agent.cc)
target_compile_options(own_agent PRIVATE ${SAFEVLN_WARNINGS})
target_link_libraries(own_agent PRIVATE safevln_safety)
set_target_properties(own_agent PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

if(SAFEVLN_BUILD_TESTS)
  # The example's waypoints avoid the wall it scans, and a stall re-selects.
  add_test(NAME example_own_agent COMMAND own_agent)
  set_tests_properties(example_own_agent PROPERTIES LABELS fast
    PASS_REGULAR_EXPRESSION "re-selected waypoint [0-9]"
    FAIL_REGULAR_EXPRESSION "in the wall: yes")
endif()

add_test(NAME cli_bad_input
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bad_input_test.sh $<TARGET_FILE:safevln>
                 ${PROJECT_SOURCE_DIR}/../shared/data)
set_tests_properties(cli_bad_input PROPERTIES LABELS fast)
add_test(NAME cli_lidar_waypoints
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/lidar_waypoints_test.sh $<TARGET_FILE:safevln>
                 ${PROJECT_SOURCE_DIR}/../shared/data)
set_tests_properties(cli_lidar_waypoints PROPERTIES LABELS fast)
add_test(NAME cli_readers
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/readers_test.sh $<TARGET_FILE:safevln>
                 ${PROJECT_SOURCE_DIR}/../shared/data)
set_tests_properties(cli_readers PROPERTIES LABELS fast)
add_test(NAME cli_consistency
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/consistency_test.sh $<TARGET_FILE:safevln>
                 ${PROJECT_SOURCE_DIR}/../shared/data)
set_tests_properties(cli_consistency PROPERTIES LABELS fast)
add_test(NAME cli_flags
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/flags_test.sh $<TARGET_FILE:safevln>
                 ${PROJECT_SOURCE_DIR}/../shared/data)
set_tests_properties(cli_flags PROPERTIES LABELS fast)
add_test(NAME cli_outputs
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/outputs_test.sh $<TARGET_FILE:safevln>)
set_tests_properties(cli_outputs PROPERTIES LABELS slow)
add_test(NAME cli_resume
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/resume_test.sh $<TARGET_FILE:safevln>)
set_tests_properties(cli_resume PROPERTIES LABELS slow)
add_test(NAME cli_check_retrain
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_retrain_test.sh $<TARGET_FILE:safevln>)
set_tests_properties(cli_check_retrain PROPERTIES LABELS fast)

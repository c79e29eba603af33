safevln_test(eval_test SOURCES metrics_test.cc DEPS safevln_eval)
safevln_test(eval_runner_test SOURCES episode_runner_test.cc DEPS safevln_eval)
safevln_test(eval_compare_test SOURCES compare_test.cc DEPS safevln_eval)
safevln_test(waypoint_collision_test SOURCES waypoint_collision_test.cc DEPS safevln_eval)

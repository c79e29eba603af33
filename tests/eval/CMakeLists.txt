safevln_test(eval_test SOURCES metrics_test.cc DEPS safevln_eval)
safevln_test(eval_runner_test SOURCES episode_runner_test.cc DEPS safevln_eval)

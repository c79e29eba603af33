safevln_test(eval_test SOURCES metrics_test.cc DEPS safevln_eval)

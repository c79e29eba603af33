safevln_test(core_test SOURCES core_test.cc DEPS safevln_core)

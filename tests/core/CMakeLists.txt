safevln_test(core_test SOURCES core_test.cc DEPS safevln_core)
safevln_test(output_path_test SOURCES output_path_test.cc DEPS safevln_core)
safevln_test(sha256_test SOURCES sha256_test.cc DEPS safevln_core)

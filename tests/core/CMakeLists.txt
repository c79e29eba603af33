safevln_test(core_test SOURCES core_test.cc DEPS safevln_core)
safevln_test(output_path_test SOURCES output_path_test.cc DEPS safevln_core)
safevln_test(core_point_index_test SOURCES point_index_test.cc DEPS safevln_core)
safevln_test(printable_test SOURCES printable_test.cc DEPS safevln_core)

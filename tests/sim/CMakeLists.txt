safevln_test(sim_test SOURCES simulator_test.cc DEPS safevln_sim)

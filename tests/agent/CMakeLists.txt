safevln_test(heatmap_test SOURCES heatmap_test.cc DEPS safevln_agent)

safevln_test(render_test SOURCES render_test.cc DEPS safevln_render)

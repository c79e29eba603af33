safevln_test(grid_test
  SOURCES occupancy_grid_test.cc movingai_test.cc planner_test.cc scenario_test.cc
  DEPS safevln_grid)
safevln_test(egocentric_grid_test SOURCES egocentric_grid_test.cc
  DEPS safevln_grid safevln_render)

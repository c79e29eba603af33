safevln_test(grid_test
  SOURCES occupancy_grid_test.cc movingai_test.cc planner_test.cc scenario_test.cc
  DEPS safevln_grid)

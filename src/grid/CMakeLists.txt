safevln_module(grid
  SOURCES occupancy_grid.cc path.cc search_state.cc astar.cc jps.cc movingai.cc grid_bench.cc
          egocentric_grid.cc
  DEPS safevln_core safevln_sensors)

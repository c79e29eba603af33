safevln_module(sensors
  SOURCES polar_grid.cc laser_scan.cc carmen_log.cc depth_lidar.cc
  DEPS safevln_core)

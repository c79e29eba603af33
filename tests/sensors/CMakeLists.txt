safevln_test(sensors_test
  SOURCES laser_scan_test.cc carmen_log_test.cc depth_lidar_test.cc
  DEPS safevln_sensors safevln_safety)
safevln_test(lidar_render_test SOURCES lidar_render_test.cc DEPS safevln_sensors safevln_render)

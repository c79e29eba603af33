safevln_test(safety_test
  SOURCES heatmap_test.cc occupancy_mask_test.cc depth_mask_test.cc stall_detector_test.cc
          candidate_ranking_test.cc safety_layer_test.cc
  DEPS safevln_safety)

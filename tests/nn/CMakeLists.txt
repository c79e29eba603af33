find_package(Torch REQUIRED)
# Torch-free: links safevln_nn, which loads libtorch only when a model is made.
safevln_test(waypoint_data_test SOURCES waypoint_data_test.cc DEPS safevln_nn)
safevln_test(waypoint_model_test SOURCES waypoint_model_test.cc DEPS safevln_nn ${TORCH_LIBRARIES})
safevln_test(waypoint_train_test SOURCES waypoint_train_test.cc DEPS safevln_nn)
safevln_test(waypoint_eval_test SOURCES waypoint_eval_test.cc DEPS safevln_eval)
# Learned planner and RGB encoder (planner_model_test calls the torch-free API only).
safevln_test(planner_model_test SOURCES planner_model_test.cc DEPS safevln_nn)
# Links safevln_nn only: checks that libtorch is mapped only once a model exists.
safevln_test(torch_loading_test SOURCES torch_loading_test.cc DEPS safevln_nn)
safevln_test(rgb_encoder_test SOURCES rgb_encoder_test.cc DEPS safevln_nn ${TORCH_LIBRARIES})
safevln_test(candidate_policy_test SOURCES candidate_policy_test.cc DEPS safevln_nn)

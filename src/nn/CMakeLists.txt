# The nn module is two shared libraries, and only the second one links LibTorch:
#
#   safevln_nn        torch-free: configs, data sets, the public model classes; what every
#                     consumer links. Their calls go through TorchBackend (torch_backend.h).
#   safevln_nn_torch  the networks and their training (the only files that include <torch/...>,
#                     ~12 s each to compile); it implements TorchBackend. safevln_nn dlopens it,
#                     from its own directory, the first time a model is created or loaded.
#
# Loading libtorch costs ~0.7 s and ~160 MB before main (its static initializers, ~290 shared
# libraries), so it is loaded only by the processes that run a network (docs/architecture.md).
# Both libraries hide the static modules they contain (--exclude-libs): consumers resolve core
# & co. from the archives, and --as-needed drops libsafevln_nn.so where no nn symbol is used.
find_package(Torch REQUIRED)

set(NN_TORCH_SOURCES checkpoint.cc planner_net.cc planner_train.cc rgb_encoder.cc waypoint_net.cc
                     waypoint_train.cc candidate_policy_net.cc candidate_policy_train.cc gridmm_net.cc
                     data_parallel.cc torch_backend_impl.cc)
list(TRANSFORM NN_TORCH_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
file(GLOB NN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(REMOVE_ITEM NN_SOURCES ${NN_TORCH_SOURCES})

# Both land in <build>/lib, beside each other as in an installation (bin/../lib).
add_library(safevln_nn SHARED ${NN_SOURCES})
target_include_directories(safevln_nn PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_compile_options(safevln_nn PRIVATE ${SAFEVLN_WARNINGS})
target_link_libraries(safevln_nn
  PUBLIC safevln_core safevln_scene safevln_render safevln_navmesh safevln_sensors safevln_data
  PRIVATE ${CMAKE_DL_LIBS})
target_link_options(safevln_nn INTERFACE "LINKER:--as-needed")
target_link_options(safevln_nn PRIVATE "LINKER:--exclude-libs,ALL")
set_target_properties(safevln_nn PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)

add_library(safevln_nn_torch SHARED ${NN_TORCH_SOURCES})
target_compile_options(safevln_nn_torch PRIVATE ${SAFEVLN_WARNINGS})
target_link_libraries(safevln_nn_torch PUBLIC safevln_nn PRIVATE ${TORCH_LIBRARIES})
target_link_options(safevln_nn_torch PRIVATE "LINKER:--exclude-libs,ALL")
set_target_properties(safevln_nn_torch PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib
  INSTALL_RPATH "$ORIGIN")

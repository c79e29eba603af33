# LibTorch stays private to this target: public headers in include/safevln/nn/ never include
# <torch/...>. Only waypoint_net.cc and waypoint_train.cc compile torch (~12 s each).
#
# SHARED on purpose: Torch's CMake config links libtorch with --no-as-needed, so a static
# safevln_nn would make every executable that links safevln_eval/agent load libtorch at start-up
# (0.6 s, 160 MB), used or not. As a shared library with torch private, and with --as-needed
# on its consumers, only executables that call into nn load it (and torch).
find_package(Torch REQUIRED)
file(GLOB NN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(safevln_nn SHARED ${NN_SOURCES})
target_include_directories(safevln_nn PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_compile_options(safevln_nn PRIVATE ${SAFEVLN_WARNINGS})
target_link_libraries(safevln_nn
  PUBLIC safevln_core safevln_scene safevln_render safevln_navmesh safevln_sensors safevln_data
  PRIVATE ${TORCH_LIBRARIES})
target_link_options(safevln_nn INTERFACE "LINKER:--as-needed")
target_link_options(safevln_nn PRIVATE "LINKER:--exclude-libs,ALL")

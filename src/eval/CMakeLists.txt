file(GLOB EVAL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
safevln_module(eval SOURCES ${EVAL_SOURCES} DEPS safevln_core safevln_cluster safevln_navmesh safevln_sim safevln_data safevln_agent safevln_nn)

file(GLOB SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
safevln_module(sim SOURCES ${SIM_SOURCES} DEPS safevln_core safevln_scene safevln_navmesh safevln_render)

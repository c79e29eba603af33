# Every .cc here belongs to safevln_agent; add files without editing this list.
file(GLOB SAFEVLN_AGENT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
safevln_module(agent
  SOURCES ${SAFEVLN_AGENT_SOURCES}
  DEPS safevln_core safevln_sensors safevln_safety safevln_grid safevln_navmesh safevln_sim safevln_data safevln_nn)

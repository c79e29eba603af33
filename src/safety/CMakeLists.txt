# Safe-VLN's contribution, independent of any agent, map or simulator.
file(GLOB SAFEVLN_SAFETY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
safevln_module(safety
  SOURCES ${SAFEVLN_SAFETY_SOURCES}
  DEPS safevln_core safevln_sensors)

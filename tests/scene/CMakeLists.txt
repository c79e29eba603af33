# One gtest binary per tests/scene/*_test.cc (scene_<name>). Scene tests may check generated
# scenes for navigability, so they also get the navmesh module when it exists.
set(SCENE_TEST_DEPS safevln_scene)
if(TARGET safevln_navmesh)
  list(APPEND SCENE_TEST_DEPS safevln_navmesh)
endif()
file(GLOB SCENE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
foreach(src ${SCENE_TESTS})
  get_filename_component(name ${src} NAME_WE)
  safevln_test(scene_${name} SOURCES ${src} DEPS ${SCENE_TEST_DEPS})
endforeach()

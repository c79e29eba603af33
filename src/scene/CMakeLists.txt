# Loaders are added by the scene owner; keep assimp/tinygltf private to this target.
file(GLOB SCENE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
safevln_module(scene SOURCES ${SCENE_SOURCES} DEPS safevln_core)

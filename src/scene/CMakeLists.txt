# Loaders keep assimp/tinygltf/stb private to this target: no public header includes them.
find_package(assimp REQUIRED)
find_package(TinyGLTF REQUIRED)
file(GLOB SCENE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
safevln_module(scene SOURCES ${SCENE_SOURCES} DEPS safevln_core
  PRIVATE_DEPS assimp::assimp TinyGLTF::TinyGLTF PkgConfig::STB)

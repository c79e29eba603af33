# Recast/Detour stay private: only this directory includes their headers.
find_package(Recast REQUIRED)
safevln_module(navmesh
  SOURCES navmesh.cc navmesh_build.cc navmesh_index.cc navmesh_io.cc navmesh_query.cc
          navmesh_settings.cc navmesh_tile_check.cc
  DEPS safevln_core safevln_scene
  PRIVATE_DEPS Recast::Recast Recast::Detour Recast::DetourTileCache)

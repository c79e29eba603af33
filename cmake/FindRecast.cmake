# Debian's librecast-dev ships neither a CMake config nor a .pc file: wrap it here.
# Defines Recast::Recast, Recast::Detour, Recast::DetourTileCache.
find_path(RECAST_INCLUDE_DIR Recast.h PATH_SUFFIXES recastnavigation)
find_library(RECAST_LIBRARY Recast)
find_library(DETOUR_LIBRARY Detour)
find_library(DETOUR_TILE_CACHE_LIBRARY DetourTileCache)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(Recast REQUIRED_VARS RECAST_INCLUDE_DIR RECAST_LIBRARY
                                  DETOUR_LIBRARY DETOUR_TILE_CACHE_LIBRARY)
if(Recast_FOUND)
  foreach(pair "Recast;RECAST_LIBRARY" "Detour;DETOUR_LIBRARY"
               "DetourTileCache;DETOUR_TILE_CACHE_LIBRARY")
    list(GET pair 0 tgt)
    list(GET pair 1 var)
    if(NOT TARGET Recast::${tgt})
      add_library(Recast::${tgt} UNKNOWN IMPORTED)
      set_target_properties(Recast::${tgt} PROPERTIES IMPORTED_LOCATION "${${var}}"
                            INTERFACE_INCLUDE_DIRECTORIES "${RECAST_INCLUDE_DIR}")
    endif()
  endforeach()
endif()

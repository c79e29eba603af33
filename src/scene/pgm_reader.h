// Internal: a strict PGM (P2 ASCII, P5 binary) decoder for occupancy maps. stb accepts P5 but
// silently pads truncated pixel data, and map_server's .pgm maps are the common case.
#pragma once

#include <string>

#include "safevln/core/image.h"

namespace safevln::scene_internal {

// True when `bytes` start with a PGM magic ("P2" or "P5").
bool LooksLikePgm(const std::string& bytes);

// Decodes a PGM to 8-bit grey (16-bit maps are scaled to 0..255). Throws InputError naming
// `path` on a malformed header, zero size, maxval outside 1..65535 or truncated data.
ImageU8 DecodePgm(const std::string& path, const std::string& bytes);

}  // namespace safevln::scene_internal

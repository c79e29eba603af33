// Scene file loaders (glTF/GLB, OBJ, PLY, IFC) producing a Mesh in the Habitat frame (y up,
// metres), and OBJ/PLY writers for exporting generated scenes.
//
// Every loader flattens the node hierarchy (node transforms applied), triangulates polygons,
// joins identical vertices and keeps counter-clockwise front faces. Bad input (missing file,
// unknown extension, corrupt or truncated data, NaN coordinates) throws InputError with one
// line naming the file, e.g. "scene.glb: glb: truncated file (expected 10828 bytes, got 5414)".
#pragma once

#include <string>

#include "safevln/scene/mesh.h"

namespace safevln {

// Up axis of the coordinates stored in a file. kZUp files are converted to the Habitat frame
// with habitat (x, y, z) = file (x, z, -y), which is MatterportToHabitat().
enum class UpAxis { kAuto, kYUp, kZUp };

struct LoadOptions {
  // kAuto resolves per file, see ResolveUpAxis().
  UpAxis up = UpAxis::kAuto;
  // With kAuto, read "up"/"front" from a Habitat stage config beside the file
  // (<stem>.stage_config.json), as habitat-sim does for its test scenes.
  bool use_stage_config = true;
  // Decode base-colour textures for materials without a colour factor and use the mean texel
  // colour as albedo; off = skip image decoding (faster on big textured scans).
  bool texture_colors = true;
};

// The up axis that LoadMesh() will use for `path`, and why ("forced by options", "path contains
// mp3d/", "stage config <file>", "IFC is z-up", "glTF default y-up", ...).
struct UpAxisChoice {
  UpAxis up = UpAxis::kYUp;  // never kAuto
  std::string reason;
};
// kAuto rules, first match wins: path contains "mp3d/" -> z-up; a stage config beside the file
// with an "up" vector -> that axis (only +y or +z with Habitat's default front are accepted);
// .ifc -> z-up (IFC's convention); otherwise y-up (glTF, OBJ, PLY convention).
// Throws InputError for a stage config that exists but is malformed.
UpAxisChoice ResolveUpAxis(const std::string& path, const LoadOptions& options);

// Loads .glb, .gltf, .obj, .ply or .ifc (case-insensitive extension).
// Labels: instance_id per source node/object (IFC: per building element), class_id from the
// node/object name (Blender ".001" suffixes dropped; IFC: the entity type such as "IfcWall"),
// room_id -1. One Material per source material.
Mesh LoadMesh(const std::string& path, const LoadOptions& options = {});

// Wavefront OBJ + MTL beside it (<stem>.mtl with one newmtl per material, Kd = albedo); one
// "o <class name>" group per instance so that labels survive a round trip through LoadMesh().
void SaveObj(const Mesh& mesh, const std::string& path);
// Binary little-endian PLY with per-face instance_id, class_id and material_id; class and
// material names/albedos are stored in header comments read back by LoadMesh().
void SavePly(const Mesh& mesh, const std::string& path);

}  // namespace safevln

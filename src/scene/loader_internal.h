// Shared pieces of the scene loaders (private to src/scene).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "safevln/scene/loader.h"
#include "safevln/scene/mesh.h"

namespace safevln::scene_internal {

// Each decoder returns the mesh in the file's own coordinates (before the up-axis conversion)
// and throws InputError for bad data. LoadMesh() then converts, welds and validates.
Mesh DecodeGltf(const std::string& path, bool binary, const LoadOptions& options);
Mesh DecodeObj(const std::string& path, const LoadOptions& options);
Mesh DecodePly(const std::string& path, const LoadOptions& options);
Mesh DecodeIfc(const std::string& path, const LoadOptions& options);

// Class name of a source node/object name: IFC names "IfcDoor_<name>_<guid>" give "IfcDoor",
// Blender duplicate suffixes ("Cube.006") are dropped. Empty when the name carries no class.
std::string ClassFromName(const std::string& name);
// Assimp's IFC importer adds helper nodes ("$RelAggregates", "IfcMappedItem") whose meshes
// belong to the parent element.
bool IsHelperNodeName(const std::string& name);

// sRGB-encoded 8-bit value -> linear [0, 1].
float SrgbToLinear(uint8_t v);
// Mean linear colour of 8-bit sRGB texels (`channels` 1..4, alpha ignored), subsampled to at
// most ~64k texels. Returns false for an empty image.
bool MeanTexelColor(const uint8_t* pixels, int width, int height, int channels, Vec3f* mean);
// Decodes an image file/buffer with stb_image and returns its mean colour; false on failure.
bool MeanColorOfEncodedImage(const uint8_t* bytes, size_t size, Vec3f* mean);
bool MeanColorOfImageFile(const std::string& path, Vec3f* mean);

// Adds one triangle with its material and label.
inline void PushTriangle(Mesh* m, uint32_t a, uint32_t b, uint32_t c, uint32_t material,
                         const TriangleLabel& label) {
  m->triangles.push_back({a, b, c});
  m->triangle_material.push_back(material);
  m->triangle_labels.push_back(label);
}

// Merges bit-identical vertex positions, drops triangles that become degenerate (repeated
// index) and vertices no triangle uses.
void WeldVertices(Mesh* mesh);
// Renumbers instance ids densely (0, 1, ...) in order of first appearance.
void CompactInstanceIds(Mesh* mesh);

// Lower-case extension including the dot (".glb"), empty when none.
std::string LowerExtension(const std::string& path);
// Directory part of a path ("" -> ".").
std::string DirName(const std::string& path);

}  // namespace safevln::scene_internal

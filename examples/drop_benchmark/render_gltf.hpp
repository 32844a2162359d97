#pragma once
// glTF 2.0 export of a rendered scene (tinygltf, Debian libtinygltf-dev): one mesh per piece with
// two primitives, its outer surface (material "outer") and its crack faces (material "crack"),
// each placed by a node; a root node turns drop_benchmark's z up into glTF's y up; a square of
// floor (material "floor") under the scene. Open the .glb in any glTF viewer (Blender, f3d, ...).

#include <string>
#include <vector>

#include "render.hpp"

namespace render {

/// Writes `scene` as binary glTF (.glb) to `path`; on failure returns false and sets *error.
bool write_gltf(const std::string& path, const std::vector<Instance>& scene, double floor_half_size, std::string* error);

}  // namespace render

#pragma once
// glTF 2.0 binary (.glb) encoding of an export mesh: what game engines, three.js and
// Blender import directly, with no text parsing and the indexed vertices kept shared.
#include <string>

#include "renderer/mesh/mesh_export.h"

namespace tpps {

/// A .glb file holding `mesh` as one triangle primitive: POSITION (float32 VEC3, with the
/// min/max glTF requires, taken from the float32 values written) and uint32 indices, in
/// scene coordinates (no node transform). No NORMAL attribute: glTF readers then compute
/// flat normals, which is what a faceted boundary wants (per-vertex normals would be
/// averaged across sharp edges). An empty mesh gives a scene with no nodes.
std::string encode_glb(const Mesh& mesh);

}  // namespace tpps

#pragma once
// Mesh export (`tpps mesh`, POST /v1/mesh): the boundary of each solid as a watertight,
// outward-oriented triangle mesh, evaluated in double on the CPU, written as STL/OBJ/PLY/GLB.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

#include "renderer/scene/scene.h"

namespace tpps {

/// The file formats, in the order of the "format" field's choices (request_fields.cpp).
enum class MeshFormat { Stl, Obj, Ply, Glb };

/// The "mesh" member of a mesh request: {"tolerance": t (world units), "format": "stl|obj|ply|glb"}.
struct MeshOptions {
  double tolerance = 0.0;  // chord tolerance; 0: 1e-4 of each solid's bounding-box diameter
  MeshFormat format = MeshFormat::Stl;
  bool has_format = false;
};

/// Indexed triangles; `solid_of[t]` is the solid triangle t came from.
struct Mesh {
  std::vector<glm::dvec3> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<std::uint32_t> solid_of;
};

/// Most triangles one request may produce (a too-small tolerance is refused, not attempted).
inline constexpr long long kMaxMeshTriangles = 1LL << 22;

/// Parses the optional "mesh" member (`value` may be null). Errors name "mesh.<field>".
MeshOptions parse_mesh_options(const nlohmann::json& value);
/// "stl" -> MeshFormat; `path` names the field in the error.
MeshFormat parse_mesh_format(const std::string& name, const std::string& path);
/// A whole mesh request: the scene (without "mesh") and the options.
Scene parse_mesh_request(const nlohmann::json& request, MeshOptions& options);

/// Where each triangle of mesh_solid() came from: its parameter face (0..5 = u=0 ... w=1)
/// and the (u, v, w) of its three corners before welding, so a caller can refine a point on
/// a triangle back onto the true face (the Embree peer in renderer/peer does).
struct MeshParameters {
  std::vector<std::uint8_t> face;                    // per triangle
  std::vector<std::array<glm::dvec3, 3>> corner_uvw;  // per triangle, in triangle order
};

/// The boundary of `solid`: one lattice over the six faces of the parameter cube (shared
/// edges share vertices), resolution per parameter axis from a chord-error estimate
/// (normal curvature of each face, curvature of each edge), collapsed faces welded away,
/// orientation flipped where the signed volume is negative. `tolerance` <= 0: default.
/// `parameters`, when given, receives each triangle's face and corner parameters.
Mesh mesh_solid(const Solid& solid, double tolerance, MeshParameters* parameters = nullptr);
/// Every solid of the scene, appended.
Mesh mesh_scene(const Scene& scene, const MeshOptions& options);

/// Signed volume (divergence theorem); positive for an outward-oriented closed mesh.
double mesh_volume(const Mesh& mesh);

/// The file bytes: binary STL (float32), OBJ (text, %.17g), binary little-endian PLY (double),
/// glTF 2.0 binary (float32 positions, uint32 indices; renderer/mesh/mesh_glb.h).
std::string encode_mesh(const Mesh& mesh, MeshFormat format);
/// The media type of the file (model/stl, model/obj, application/x-ply, model/gltf-binary).
const char* mesh_content_type(MeshFormat format);
/// The format's name, which is also its file extension ("stl", ..., "glb").
std::string to_string(MeshFormat format);

}  // namespace tpps

#include "renderer/mesh/mesh_export.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <unordered_map>

#include <glm/geometric.hpp>

#include "renderer/core/error.h"
#include "renderer/mesh/mesh_glb.h"
#include "renderer/scene/json_fields.h"
#include "renderer/scene/request_fields.h"
#include "renderer/reference/reference_detail.h"
#include "renderer/scene/scene_json.h"

namespace tpps {

using nlohmann::json;
using reference::detail::face_axes;
using reference::detail::SolidEval;

MeshFormat parse_mesh_format(const std::string& name, const std::string& path) {
  const std::vector<std::string>& names = request_fields::mesh_options().field("format").choices;  // enum order
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<MeshFormat>(i);
  throw UserError(path, "unknown mesh format '" + name + "' (expected " + fields::listed(names) + ")");
}

std::string to_string(MeshFormat f) {
  switch (f) {
    case MeshFormat::Stl: return "stl";
    case MeshFormat::Obj: return "obj";
    case MeshFormat::Ply: return "ply";
    case MeshFormat::Glb: return "glb";
  }
  return "stl";
}

const char* mesh_content_type(MeshFormat f) {
  switch (f) {
    case MeshFormat::Stl: return "model/stl";
    case MeshFormat::Obj: return "model/obj";
    case MeshFormat::Ply: return "application/x-ply";
    case MeshFormat::Glb: return "model/gltf-binary";
  }
  return "application/octet-stream";
}

MeshOptions parse_mesh_options(const json& value) {
  MeshOptions o;
  if (value.is_null()) return o;
  const fields::ObjectSpec& t = request_fields::mesh_options();
  fields::check_object(t, value, "mesh");
  if (value.contains("tolerance")) o.tolerance = fields::read_number(t, value, "mesh", "tolerance");  // > 0
  if (value.contains("format")) {
    o.format = parse_mesh_format(json_fields::string(value["format"], "mesh.format"), "mesh.format");
    o.has_format = true;
  }
  return o;
}

Scene parse_mesh_request(const json& request, MeshOptions& options) {
  if (!request.is_object()) throw UserError("", "expected a JSON object (a scene), got " + json_fields::describe(request));
  json scene = request;
  json mesh;
  if (auto it = scene.find("mesh"); it != scene.end()) {
    // Present means an object: "mesh": null is not the same as no "mesh" (the schema agrees).
    if (!it->is_object()) throw UserError("mesh", "expected an object, got " + json_fields::describe(*it));
    mesh = *it;
    scene.erase(it);
  }
  options = parse_mesh_options(mesh);
  return parse_scene(scene);
}

namespace {

constexpr int kSamples = 24;   // per face side, for the curvature and bounding-box estimate
constexpr int kMaxAxis = 4096;  // lattice cells per parameter axis

glm::dvec3 cube_point(int face, double x, double y) { return reference::detail::face_uvw(face, x, y); }

// Max curvature measures of one solid per parameter axis, and its bounding-box diameter.
struct Estimate {
  double need[3] = {0, 0, 0};  // |d²M/da²| that the chord along axis a must resolve
  double mixed[3] = {0, 0, 0};  // per face: |n·M_xy| (indexed by the fixed axis)
  double diameter = 0.0;
};

Estimate estimate(const SolidEval& ev) {
  Estimate e;
  glm::dvec3 lo(INFINITY), hi(-INFINITY);
  const double h = 1e-3;
  for (int face = 0; face < 6; ++face) {
    int ax, ay;
    face_axes(face, ax, ay);
    const int fixed = face / 2;
    for (int i = 0; i <= kSamples; ++i)
      for (int j = 0; j <= kSamples; ++j) {
        const double x = h + (1 - 2 * h) * i / kSamples, y = h + (1 - 2 * h) * j / kSamples;
        auto M = [&](double dx, double dy) { return ev.point(cube_point(face, x + dx, y + dy)); };
        const glm::dvec3 m = M(0, 0);
        lo = glm::min(lo, m), hi = glm::max(hi, m);
        const glm::dvec3 mxx = (M(h, 0) - 2.0 * m + M(-h, 0)) / (h * h);
        const glm::dvec3 myy = (M(0, h) - 2.0 * m + M(0, -h)) / (h * h);
        const glm::dvec3 mxy = (M(h, h) - M(h, -h) - M(-h, h) + M(-h, -h)) / (4 * h * h);
        const glm::dvec3 n = glm::cross(M(h, 0) - M(-h, 0), M(0, h) - M(0, -h));
        const double len = glm::length(n);
        if (len > 1e-300) {
          const glm::dvec3 u = n / len;
          e.need[ax] = std::max(e.need[ax], std::abs(glm::dot(u, mxx)));
          e.need[ay] = std::max(e.need[ay], std::abs(glm::dot(u, myy)));
          e.mixed[fixed] = std::max(e.mixed[fixed], std::abs(glm::dot(u, mxy)));
        }
        // The face's boundary curves: their whole curvature, not only the normal part.
        if (j == 0 || j == kSamples) e.need[ax] = std::max(e.need[ax], glm::length(mxx));
        if (i == 0 || i == kSamples) e.need[ay] = std::max(e.need[ay], glm::length(myy));
      }
  }
  for (int face = 0; face < 6; ++face)  // corners too (the samples stop h short of them)
    for (int c = 0; c < 4; ++c) {
      const glm::dvec3 m = ev.point(cube_point(face, c & 1, c >> 1));
      lo = glm::min(lo, m), hi = glm::max(hi, m);
    }
  e.diameter = glm::length(hi - lo);
  return e;
}

// Welds points closer than `eps` (hash grid of cell eps, 27 neighbours).
class Welder {
 public:
  explicit Welder(double eps) : eps_(eps > 0 ? eps : 1e-300) {}
  std::uint32_t add(const glm::dvec3& p, std::vector<glm::dvec3>& out) {
    const long long cx = cell(p.x), cy = cell(p.y), cz = cell(p.z);
    for (long long dx = -1; dx <= 1; ++dx)
      for (long long dy = -1; dy <= 1; ++dy)
        for (long long dz = -1; dz <= 1; ++dz) {
          auto it = grid_.find(key(cx + dx, cy + dy, cz + dz));
          if (it == grid_.end()) continue;
          for (std::uint32_t k : it->second)
            if (glm::length(out[k] - p) <= eps_) return k;
        }
    out.push_back(p);
    const auto k = static_cast<std::uint32_t>(out.size() - 1);
    grid_[key(cx, cy, cz)].push_back(k);
    return k;
  }

 private:
  long long cell(double v) const { return static_cast<long long>(std::floor(v / eps_)); }
  static std::uint64_t key(long long x, long long y, long long z) {
    return (static_cast<std::uint64_t>(x) * 73856093u) ^ (static_cast<std::uint64_t>(y) * 19349663u) ^
           (static_cast<std::uint64_t>(z) * 83492791u);
  }
  double eps_;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> grid_;
};

}  // namespace

Mesh mesh_solid(const Solid& solid, double tolerance, MeshParameters* parameters) {
  const SolidEval ev(solid);
  const Estimate e = estimate(ev);
  const double tol = tolerance > 0 ? tolerance : 1e-4 * std::max(e.diameter, 1e-300);
  // Linear interpolation over a cell errs by at most (hx²|Mxx| + 2hxhy|Mxy| + hy²|Myy|)/8:
  // a third of the tolerance to each term.
  int n[3];
  for (int a = 0; a < 3; ++a) {
    const double cells = std::ceil(std::sqrt(3.0 * e.need[a] / (8.0 * tol)) - 1e-9);
    n[a] = static_cast<int>(std::clamp(std::isfinite(cells) ? cells : kMaxAxis, 1.0, double(kMaxAxis)));
  }
  for (int fixed = 0; fixed < 3; ++fixed) {  // hx·hy·|Mxy|/4 <= tol/3
    const int a = fixed == 0 ? 1 : 0, b = fixed == 2 ? 1 : 2;
    const double want = 3.0 * e.mixed[fixed] / (4.0 * tol);
    const double have = double(n[a]) * n[b];
    if (want > have) {
      const double s = std::sqrt(want / have);
      n[a] = static_cast<int>(std::min<double>(kMaxAxis, std::ceil(n[a] * s)));
      n[b] = static_cast<int>(std::min<double>(kMaxAxis, std::ceil(n[b] * s)));
    }
  }
  const long long tris = 4LL * (1LL * n[0] * n[1] + 1LL * n[1] * n[2] + 1LL * n[0] * n[2]);
  if (tris > kMaxMeshTriangles)
    throw UserError("mesh.tolerance",
                    "tolerance " + std::to_string(tol) + " needs " + std::to_string(tris) + " triangles (at most " +
                        std::to_string(kMaxMeshTriangles) + "); use a larger tolerance");

  Mesh mesh;
  Welder weld(1e-9 * std::max(e.diameter, 1e-300));
  // Lattice vertices on the cube surface, keyed by integer lattice coordinates.
  std::unordered_map<std::uint64_t, std::uint32_t> lattice;
  auto vertex = [&](int i, int j, int k) {
    const std::uint64_t key = (std::uint64_t(i) << 42) | (std::uint64_t(j) << 21) | std::uint64_t(k);
    auto it = lattice.find(key);
    if (it != lattice.end()) return it->second;
    const glm::dvec3 uvw(double(i) / n[0], double(j) / n[1], double(k) / n[2]);
    const std::uint32_t id = weld.add(ev.point(uvw), mesh.vertices);
    lattice.emplace(key, id);
    return id;
  };
  const double min_area2 = std::pow(1e-12 * std::max(e.diameter, 1e-300), 4);
  int face = 0;
  glm::dvec3 corner[4];  // parameters of the current quad's corners (q order)
  auto triangle = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c, int ia, int ib, int ic) {
    if (a == b || b == c || a == c) return;
    const glm::dvec3 cr = glm::cross(mesh.vertices[b] - mesh.vertices[a], mesh.vertices[c] - mesh.vertices[a]);
    if (glm::dot(cr, cr) <= min_area2) return;  // collapsed (collinear) triangle
    mesh.triangles.push_back({a, b, c});
    if (parameters) {
      parameters->face.push_back(static_cast<std::uint8_t>(face));
      parameters->corner_uvw.push_back({corner[ia], corner[ib], corner[ic]});
    }
  };
  for (face = 0; face < 6; ++face) {
    int ax, ay;
    face_axes(face, ax, ay);
    const int fixed = face / 2;
    // Outward in parameter space: e_x × e_y must point to +fixed on the 1-face, -fixed on the 0-face.
    glm::dvec3 ex(0.0), ey(0.0), out(0.0);
    ex[ax] = 1, ey[ay] = 1, out[fixed] = (face & 1) ? 1 : -1;
    const bool flip = glm::dot(glm::cross(ex, ey), out) < 0;
    for (int i = 0; i < n[ax]; ++i)
      for (int j = 0; j < n[ay]; ++j) {
        int c[4][3];
        const int di[4] = {0, 1, 1, 0}, dj[4] = {0, 0, 1, 1};
        std::uint32_t q[4];
        for (int k = 0; k < 4; ++k) {
          c[k][fixed] = (face & 1) ? n[fixed] : 0;
          c[k][ax] = i + di[k];
          c[k][ay] = j + dj[k];
          q[k] = vertex(c[k][0], c[k][1], c[k][2]);
          corner[k] = glm::dvec3(double(c[k][0]) / n[0], double(c[k][1]) / n[1], double(c[k][2]) / n[2]);
        }
        if (flip) std::swap(q[1], q[3]), std::swap(corner[1], corner[3]);
        const auto& V = mesh.vertices;
        if (glm::length(V[q[0]] - V[q[2]]) <= glm::length(V[q[1]] - V[q[3]])) {
          triangle(q[0], q[1], q[2], 0, 1, 2);
          triangle(q[0], q[2], q[3], 0, 2, 3);
        } else {
          triangle(q[0], q[1], q[3], 0, 1, 3);
          triangle(q[1], q[2], q[3], 1, 2, 3);
        }
      }
  }
  if (mesh_volume(mesh) < 0) {
    for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
    if (parameters)
      for (auto& c : parameters->corner_uvw) std::swap(c[1], c[2]);
  }
  mesh.solid_of.assign(mesh.triangles.size(), 0);
  return mesh;
}

Mesh mesh_scene(const Scene& scene, const MeshOptions& options) {
  Mesh all;
  for (std::size_t s = 0; s < scene.solids.size(); ++s) {
    Mesh m;
    try {
      m = mesh_solid(scene.solids[s], options.tolerance);
    } catch (const UserError& e) {
      if (scene.solids.size() == 1) throw;
      throw UserError(e.path(), "solids[" + std::to_string(s) + "]: " + e.message(), e.kind());
    }
    const auto base = static_cast<std::uint32_t>(all.vertices.size());
    all.vertices.insert(all.vertices.end(), m.vertices.begin(), m.vertices.end());
    for (auto t : m.triangles) {
      all.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
      all.solid_of.push_back(static_cast<std::uint32_t>(s));
    }
    if (static_cast<long long>(all.triangles.size()) > kMaxMeshTriangles)
      throw UserError("mesh.tolerance", "the scene needs more than " + std::to_string(kMaxMeshTriangles) +
                                            " triangles; use a larger tolerance");
  }
  return all;
}

double mesh_volume(const Mesh& mesh) {
  double v = 0.0;
  for (const auto& t : mesh.triangles)
    v += glm::dot(mesh.vertices[t[0]], glm::cross(mesh.vertices[t[1]], mesh.vertices[t[2]]));
  return v / 6.0;
}

namespace {
template <class T>
void put(std::string& s, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));  // the build targets are little-endian
  s.append(b, sizeof(T));
}
}  // namespace

std::string encode_mesh(const Mesh& mesh, MeshFormat format) {
  if (format == MeshFormat::Glb) return encode_glb(mesh);
  std::string s;
  const auto& V = mesh.vertices;
  if (format == MeshFormat::Stl) {
    std::string header = "tpps mesh (binary STL)";
    header.resize(80, ' ');
    s = header;
    put<std::uint32_t>(s, static_cast<std::uint32_t>(mesh.triangles.size()));
    for (const auto& t : mesh.triangles) {
      glm::dvec3 n = glm::cross(V[t[1]] - V[t[0]], V[t[2]] - V[t[0]]);
      const double len = glm::length(n);
      n = len > 0 ? n / len : n;
      for (int k = 0; k < 3; ++k) put<float>(s, static_cast<float>(n[k]));
      for (int c = 0; c < 3; ++c)
        for (int k = 0; k < 3; ++k) put<float>(s, static_cast<float>(V[t[c]][k]));
      put<std::uint16_t>(s, 0);
    }
  } else if (format == MeshFormat::Obj) {
    char line[128];
    s = "# tpps mesh\n";
    for (const auto& p : V) {
      std::snprintf(line, sizeof line, "v %.17g %.17g %.17g\n", p.x, p.y, p.z);
      s += line;
    }
    for (const auto& t : mesh.triangles) {
      std::snprintf(line, sizeof line, "f %u %u %u\n", t[0] + 1, t[1] + 1, t[2] + 1);
      s += line;
    }
  } else {
    s = "ply\nformat binary_little_endian 1.0\ncomment tpps mesh\nelement vertex " + std::to_string(V.size()) +
        "\nproperty double x\nproperty double y\nproperty double z\nelement face " +
        std::to_string(mesh.triangles.size()) + "\nproperty list uchar uint vertex_indices\nend_header\n";
    for (const auto& p : V)
      for (int k = 0; k < 3; ++k) put<double>(s, p[k]);
    for (const auto& t : mesh.triangles) {
      put<std::uint8_t>(s, 3);
      for (int k = 0; k < 3; ++k) put<std::uint32_t>(s, t[k]);
    }
  }
  return s;
}

}  // namespace tpps

#include "renderer/peer/peer_scenes.h"

#include <cmath>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <nlohmann/json.hpp>

#include "renderer/accuracy/trace.h"
#include "renderer/core/error.h"
#include "renderer/oracle/polytope.h"
#include "renderer/scene/scene_json.h"

namespace tpps::peer {

namespace {

using nlohmann::json;

glm::dvec3 f32(const glm::dvec3& v) { return float_rounded(v); }

glm::dvec3 unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  return glm::normalize(glm::dvec3(n(rng), n(rng), n(rng)));
}

// A point with coordinates k/8, k in [-32, 32] (exact in float32).
glm::dvec3 dyadic(std::mt19937_64& rng) {
  std::uniform_int_distribution<int> k(-32, 32);
  return {k(rng) / 8.0, k(rng) / 8.0, k(rng) / 8.0};
}

double volume(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c, const glm::dvec3& d) {
  return glm::dot(b - a, glm::cross(c - a, d - a));
}

// A random rotation (columns orthonormal).
glm::dmat3 rotation(std::mt19937_64& rng) {
  const glm::dvec3 x = unit(rng);
  const glm::dvec3 y = glm::normalize(glm::cross(x, unit(rng)));
  return glm::dmat3(x, y, glm::cross(x, y));
}

json points_json(const std::vector<std::string>& names, const std::vector<glm::dvec3>& pts) {
  json p = json::object();
  for (std::size_t i = 0; i < names.size(); ++i) p[names[i]] = {pts[i].x, pts[i].y, pts[i].z};
  return p;
}

// The weight-defined solid O + Σ axes·weights, with the axis points transformed.
json weighted(const glm::dvec3& o, const std::vector<glm::dvec3>& axes, const std::vector<std::string>& weights) {
  std::vector<std::string> names = {"O", "X", "Y", "Z"};
  std::vector<glm::dvec3> pts = {o};
  for (const glm::dvec3& a : axes) pts.push_back(a);
  json w = json::object();
  for (std::size_t i = 0; i < weights.size(); ++i) w[names[i + 1]] = weights[i];
  return {{"points", points_json(names, pts)}, {"weights", w}};
}

// A preset over four random dyadic points spanning at least volume `min_volume`.
json preset(const std::string& name, std::mt19937_64& rng, double min_volume = 2.0) {
  glm::dvec3 a, b, c, d;
  do a = dyadic(rng), b = dyadic(rng), c = dyadic(rng), d = dyadic(rng);
  while (std::abs(volume(a, b, c, d)) < min_volume);
  return {{"preset", name}, {"points", points_json({"A", "B", "C", "D"}, {a, b, c, d})}};
}

// Applies x -> s·R·x + t to every point of a solid JSON, rounding to float32.
void transform(json& solid, double s, const glm::dmat3& R, const glm::dvec3& t) {
  for (auto& [name, p] : solid["points"].items()) {
    const glm::dvec3 x(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
    const glm::dvec3 y = f32(s * (R * x) + t);
    p = {y.x, y.y, y.z};
  }
}

const char* kCylinder[] = {"v*cos(u*pi/2)", "v*sin(u*pi/2)", "w"};
const char* kShell[] = {"(0.5+w)*sin(v*pi/2)*cos(u*pi/2)", "(0.5+w)*sin(v*pi/2)*sin(u*pi/2)", "(0.5+w)*cos(v*pi/2)"};
const char* kSector[] = {"v*sin(w*pi/2)*cos(u*pi/2)", "v*sin(w*pi/2)*sin(u*pi/2)", "v*cos(w*pi/2)"};
const char* kAnnulus[] = {"(1+v)*cos(u*pi/2)", "(1+v)*sin(u*pi/2)", "w"};

json curved(const char* const (&w)[3], std::mt19937_64& rng) {
  std::uniform_real_distribution<double> len(0.5, 2.0);
  return weighted({0, 0, 0}, {{len(rng), 0, 0}, {0, len(rng), 0}, {0, 0, len(rng)}}, {w[0], w[1], w[2]});
}

json solid_of(const std::string& family, std::mt19937_64& rng) {
  if (family == "vertex-graze") return preset("tetrahedron", rng);
  if (family == "tetrahedron" || family == "prism" || family == "pyramid" || family == "parallelepiped")
    return preset(family, rng);
  if (family == "hexahedron") {  // a unit brick with jittered corners: bilinear faces
    std::uniform_real_distribution<double> j(-0.2, 0.2);
    const int corner[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
    std::vector<glm::dvec3> pts;
    for (const auto& c : corner) pts.push_back(glm::dvec3(c[0], c[1], c[2]) * 2.0 + glm::dvec3(j(rng), j(rng), j(rng)));
    json s = {{"preset", "hexahedron"}, {"points", points_json({"A", "B", "C", "D", "E", "F", "G", "H"}, pts)}};
    transform(s, 1.0, rotation(rng), glm::dvec3(0.0));
    return s;
  }
  if (family == "cylinder-sector" || family == "sphere-shell" || family == "sphere-sector" ||
      family == "annulus-sector") {
    json s = curved(family == "cylinder-sector" ? kCylinder
                    : family == "sphere-shell"  ? kShell
                    : family == "sphere-sector" ? kSector
                                                : kAnnulus,
                    rng);
    transform(s, 1.0, rotation(rng), dyadic(rng));
    return s;
  }
  if (family == "thin") {  // a parallelepiped 2⁻¹⁰ thick
    glm::dvec3 a = dyadic(rng), b, c;
    do b = dyadic(rng), c = dyadic(rng);
    while (glm::length(glm::cross(b - a, c - a)) < 2.0);
    const glm::dvec3 n = glm::normalize(glm::cross(b - a, c - a));
    const glm::dvec3 d = f32(a + std::ldexp(1.0, -10) * n + 0.25 * (b - a));
    return {{"preset", "parallelepiped"}, {"points", points_json({"A", "B", "C", "D"}, {a, b, c, d})}};
  }
  // far / tiny / huge: a tetrahedron or a cylinder sector moved or scaled.
  std::bernoulli_distribution coin(0.5);
  json s = coin(rng) ? preset("tetrahedron", rng) : curved(kCylinder, rng);
  if (family == "far") {
    const glm::dvec3 t(coin(rng) ? 8192 : -8192, coin(rng) ? 8192 : -4096, coin(rng) ? 16384 : -8192);
    transform(s, 1.0, glm::dmat3(1.0), t);
  } else if (family == "tiny") {
    transform(s, std::ldexp(1.0, -30), glm::dmat3(1.0), glm::dvec3(0.0));
  } else if (family == "huge") {
    transform(s, std::ldexp(1.0, 30), glm::dmat3(1.0), glm::dvec3(0.0));
  } else {
    throw InternalError("peer: unknown family " + family);
  }
  return s;
}

}  // namespace

const std::vector<std::string>& peer_families() {
  static const std::vector<std::string> f = {"tetrahedron",   "prism",          "pyramid",      "parallelepiped",
                                             "hexahedron",    "cylinder-sector", "sphere-shell", "sphere-sector",
                                             "annulus-sector", "thin",          "far",          "tiny",
                                             "huge",          "vertex-graze"};
  return f;
}

PeerScene random_peer_scene(const std::string& family, std::mt19937_64& rng, int image, int segments) {
  PeerScene out;
  out.family = family;
  const json solid = solid_of(family, rng);
  Scene& sc = out.scene;
  sc.solids.push_back(parse_solid(solid, "solids[0]", 0));
  try {
    solid_polytope(sc.solids[0], "solid");
    out.faceted = true;
  } catch (const UserError&) {
  }
  // Bounds from the points' hull (enough for the camera and segment boxes).
  glm::dvec3 lo(INFINITY), hi(-INFINITY);
  for (const glm::dvec3& p : sc.solids[0].points) lo = glm::min(lo, p), hi = glm::max(hi, p);
  const glm::dvec3 centre = 0.5 * (lo + hi);
  const double size = glm::length(hi - lo);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  CameraRequest& cam = sc.camera;
  cam.has_eye = true;
  cam.target = f32(centre + 0.15 * size * U(rng) * unit(rng));
  cam.eye = f32(*cam.target + size * (0.9 + 2.6 * U(rng)) * unit(rng));
  cam.up = unit(rng);
  cam.fov_y_deg = 25.0 + 35.0 * U(rng);
  if (U(rng) < 0.2) {
    cam.projection = Projection::Orthographic;
    cam.ortho_height = size * (0.8 + 0.7 * U(rng));
  }
  sc.image.width = sc.image.height = image;
  // The scene as a request `tpps render` takes (pixel rays reproduce exactly; api.md).
  json camera = {{"eye", {cam.eye.x, cam.eye.y, cam.eye.z}},
                 {"target", {cam.target->x, cam.target->y, cam.target->z}},
                 {"up", {cam.up.x, cam.up.y, cam.up.z}},
                 {"fov_y_deg", cam.fov_y_deg}};
  if (cam.projection == Projection::Orthographic) camera["projection"] = "orthographic", camera["height"] = *cam.ortho_height;
  out.description = json{{"solids", {solid}}, {"camera", camera}, {"image", {{"width", image}, {"height", image}}}}.dump();
  const bool graze = family == "vertex-graze";
  glm::dvec3 centroid(0.0);
  for (const glm::dvec3& p : sc.solids[0].points) centroid += p / double(sc.solids[0].points.size());
  for (int i = 0; i < segments; ++i) {
    if (graze && i % 2 == 0) {  // passing 1 to 4 float32 ulps outside a vertex, across it
      const glm::dvec3 v = sc.solids[0].points[std::uniform_int_distribution<int>(0, 3)(rng)];
      const glm::dvec3 o = glm::normalize(v - centroid), r = glm::normalize(glm::cross(o, unit(rng)));
      const double mag = std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z), 1e-30});
      const glm::dvec3 x = v + (1.0 + 3.0 * U(rng)) * std::ldexp(mag, -23) * o;
      out.segments.push_back({f32(x - size * r), f32(x + size * (0.2 + U(rng)) * r)});
      continue;
    }
    auto point = [&] {
      return centre + 0.8 * (hi - lo) * glm::dvec3(U(rng) - 0.5, U(rng) - 0.5, U(rng) - 0.5) * 2.0;
    };
    out.segments.push_back({f32(point()), f32(point())});
  }
  return out;
}

}  // namespace tpps::peer

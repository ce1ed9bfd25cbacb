#include "renderer/scene_json.h"

#include <cmath>
#include <regex>

#include "renderer/error.h"
#include "renderer/json_fields.h"
#include "renderer/presets.h"
#include "renderer/solid_checks.h"

namespace tpps {

using nlohmann::json;
using namespace json_fields;

std::string to_string(ImageFormat format) { return format == ImageFormat::Png ? "png" : "exr"; }

Method parse_method(const json& value, const std::string& path) {
  std::string name = string(value, path);
  for (const MethodInfo& m : methods()) {
    if (m.name != name) continue;
    if (!m.available)
      throw UserError(path, "method '" + name + "' is not available in this build (available: " +
                                available_method_names() + ")", "not_renderable");
    return m.method;
  }
  std::vector<std::string> names;
  for (const MethodInfo& m : methods()) names.push_back(m.name);
  std::string hint = nearest(name, names);
  throw UserError(path, "unknown method '" + name + "'" +
                            (hint.empty() ? "" : "; did you mean '" + hint + "'?") +
                            " (available: " + available_method_names() + ")");
}

namespace {

// Distinct default colours for solids without one.
glm::dvec3 default_color(std::size_t index) {
  static const glm::dvec3 palette[] = {{0.90, 0.55, 0.25}, {0.30, 0.60, 0.90}, {0.45, 0.80, 0.40},
                                       {0.85, 0.35, 0.55}, {0.75, 0.70, 0.30}, {0.55, 0.45, 0.85}};
  return palette[index % std::size(palette)];
}

expr::NodePtr parse_weight(const json& value, const std::string& path) {
  std::string text = string(value, path);
  try {
    return expr::parse(text);
  } catch (const expr::ParseError& e) {
    throw UserError(path, e.what(), "invalid_expression");
  }
}

void read_points(const json& value, const std::string& path, Solid& solid) {
  if (!value.is_object()) throw UserError(path, "expected an object of named points, got " + describe(value));
  if (value.size() > static_cast<std::size_t>(kMaxPointsPerSolid))
    throw UserError(path, "too many points: " + std::to_string(value.size()) + " (at most " +
                              std::to_string(kMaxPointsPerSolid) + ")");
  static const std::regex name_re("[A-Za-z_][A-Za-z0-9_]{0,31}");
  for (const auto& [name, point] : value.items()) {
    if (!std::regex_match(name, name_re))
      throw UserError(join(path, name), "point names are identifiers (letters, digits, _; at most 32 characters)");
    solid.point_names.push_back(name);
    solid.points.push_back(vec3(point, join(path, name), -kMaxCoordinate, kMaxCoordinate));
  }
}

void read_preset_solid(const json& value, const std::string& path, Solid& solid) {
  solid.preset = string(value["preset"], join(path, "preset"));
  const Preset* preset = find_preset(solid.preset);
  if (!preset) {
    std::string hint = nearest(solid.preset, {"tetrahedron", "prism", "pyramid", "parallelepiped", "hexahedron"});
    throw UserError(join(path, "preset"),
                    "unknown preset '" + solid.preset + "'" +
                        (hint.empty() ? "" : "; did you mean '" + hint + "'?") +
                        " (presets: tetrahedron, prism, pyramid, parallelepiped, hexahedron)");
  }
  if (value.contains("weights"))
    throw UserError(join(path, "weights"), "not allowed with a preset (a preset defines its weights)");
  if (!value.contains("points")) throw UserError(join(path, "points"), "required field is missing");
  const json& points = value["points"];
  const std::string ppath = join(path, "points");
  if (!points.is_object()) throw UserError(ppath, "expected an object {\"A\": [x,y,z], ...}, got " + describe(points));
  for (std::size_t i = 0; i < preset->point_names.size(); ++i) {
    const std::string& name = preset->point_names[i];
    if (!points.contains(name)) throw UserError(join(ppath, name), "required point is missing");
    solid.point_names.push_back(name);
    solid.points.push_back(vec3(points[name], join(ppath, name), -kMaxCoordinate, kMaxCoordinate));
    solid.weights.push_back(expr::parse(preset->weights[i]));
  }
  for (const auto& [name, unused] : points.items())
    if (std::find(preset->point_names.begin(), preset->point_names.end(), name) == preset->point_names.end())
    {
      std::string names;
      for (const std::string& n : preset->point_names) names += (names.empty() ? "" : ", ") + n;
      throw UserError(join(ppath, name), "unknown point: preset '" + solid.preset + "' uses " + names);
    }
}

void read_weights_solid(const json& value, const std::string& path, Solid& solid) {
  if (!value.contains("points")) throw UserError(join(path, "points"), "required field is missing");
  if (!value.contains("weights"))
    throw UserError(join(path, "weights"), "required field is missing (or give a \"preset\")");
  read_points(value["points"], join(path, "points"), solid);
  const json& weights = value["weights"];
  const std::string wpath = join(path, "weights");
  if (!weights.is_object()) throw UserError(wpath, "expected an object {\"A\": \"expression\", ...}, got " + describe(weights));
  for (const auto& [name, unused] : weights.items())
    if (std::find(solid.point_names.begin(), solid.point_names.end(), name) == solid.point_names.end())
      throw UserError(join(wpath, name), "no point named '" + name + "' in points");
  int omitted = -1;
  solid.weights.resize(solid.points.size());
  for (std::size_t i = 0; i < solid.points.size(); ++i) {
    const std::string& name = solid.point_names[i];
    if (weights.contains(name)) {
      solid.weights[i] = parse_weight(weights[name], join(wpath, name));
    } else if (omitted >= 0) {
      throw UserError(join(wpath, name), "missing weight: only one weight may be omitted (here '" +
                                             solid.point_names[omitted] + "' and '" + name + "' are)");
    } else {
      omitted = static_cast<int>(i);
    }
  }
  if (omitted >= 0) {  // the omitted weight is 1 minus the others
    expr::NodePtr rest = expr::number(1.0);
    for (std::size_t i = 0; i < solid.weights.size(); ++i)
      if (static_cast<int>(i) != omitted) rest = expr::binary(expr::Op::Sub, rest, solid.weights[i]);
    solid.weights[omitted] = rest;
  }
}

// Sum of the weight texts in `solids` (an array of SOLID), before parsing any of them.
void check_expression_budget(const json& solids, const std::string& path) {
  std::size_t total = 0;
  for (const json& s : solids) {
    if (!s.is_object() || !s.contains("weights") || !s["weights"].is_object()) continue;
    for (const auto& [name, w] : s["weights"].items())
      if (w.is_string()) total += w.get_ref<const std::string&>().size();
  }
  if (total > kMaxExpressionBytesPerRequest)
    throw UserError(path, "the weight expressions total " + std::to_string(total) + " bytes (limit " +
                              std::to_string(kMaxExpressionBytesPerRequest) + " per request)");
}

}  // namespace

Solid parse_solid(const json& value, const std::string& path, std::size_t index) {
  require_object(value, path, {"preset", "points", "weights", "color"});
  Solid solid;
  if (value.contains("preset"))
    read_preset_solid(value, path, solid);
  else
    read_weights_solid(value, path, solid);
  solid.color = value.contains("color") ? vec3(value["color"], join(path, "color"), 0.0, 1.0)
                                        : default_color(index);
  check_points_span_3d(solid, path);
  if (solid.preset.empty()) check_weights_sum_to_one(solid, path);
  return solid;
}

namespace {

MethodOptions parse_method_options(const json& value, const std::string& path) {
  require_object(value, path, {"delta", "max_iterations", "steps", "tessellation", "precision"});
  MethodOptions o;
  if (value.contains("delta")) o.delta = number(value["delta"], join(path, "delta"), 1e-12, 0.5);
  if (value.contains("max_iterations"))
    o.max_iterations = static_cast<int>(integer(value["max_iterations"], join(path, "max_iterations"), 1, kMaxIterations));
  if (value.contains("steps")) o.steps = static_cast<int>(integer(value["steps"], join(path, "steps"), 2, 4096));
  if (value.contains("tessellation"))
    o.tessellation = static_cast<int>(integer(value["tessellation"], join(path, "tessellation"), 1, kMaxTessellation));
  if (value.contains("precision")) {
    const std::string p = string(value["precision"], join(path, "precision"));
    if (p != "float" && p != "double")
      throw UserError(join(path, "precision"), "expected \"float\" or \"double\", got \"" + p + "\"");
    o.double_precision = p == "double";
  }
  return o;
}

// tessellate draws 12 N² triangles per solid (bounded before any GL work), one sample per pixel.
void check_tessellate_options(const Scene& scene) {
  const long long n = scene.method_options.tessellation;
  const long long triangles = 12 * n * n * static_cast<long long>(scene.solids.size());
  if (scene.method == Method::Tessellate && triangles > kMaxTessellationTriangles)
    throw UserError("method_options.tessellation",
                    std::to_string(n) + " gives " + std::to_string(triangles) + " triangles for " +
                        std::to_string(scene.solids.size()) + " solid(s) (limit " +
                        std::to_string(kMaxTessellationTriangles) + "); use a smaller N");
  if (scene.method == Method::Tessellate && scene.image.samples != 1)
    throw UserError("image.samples", "tessellate rasterizes one sample per pixel; use 1 (or a ray method)");
}

CameraRequest parse_camera(const json& value, const std::string& path) {
  require_object(value, path, {"orbit", "eye", "target", "up", "fov_y_deg", "far", "projection", "height"});
  CameraRequest c;
  if (value.contains("orbit") && value.contains("eye"))
    throw UserError(join(path, "eye"), "give either \"orbit\" or \"eye\", not both");
  if (value.contains("orbit")) {
    const json& o = value["orbit"];
    const std::string opath = join(path, "orbit");
    require_object(o, opath, {"theta", "phi", "radius"});
    if (o.contains("theta")) c.theta = number(o["theta"], join(opath, "theta"), -1e6, 1e6);
    if (o.contains("phi")) c.phi = number(o["phi"], join(opath, "phi"), -1e6, 1e6);
    if (o.contains("radius")) c.radius = number(o["radius"], join(opath, "radius"), 1e-12, kMaxCoordinate);
  }
  if (value.contains("eye")) {
    c.has_eye = true;
    c.eye = vec3(value["eye"], join(path, "eye"), -kMaxCoordinate, kMaxCoordinate);
  }
  if (value.contains("up")) {
    if (!c.has_eye) throw UserError(join(path, "up"), "only used with \"eye\" (the orbit camera's up is +y)");
    c.up = vec3(value["up"], join(path, "up"), -kMaxCoordinate, kMaxCoordinate);
    if (glm::dvec3 u = c.up; u.x == 0 && u.y == 0 && u.z == 0) throw UserError(join(path, "up"), "must not be the zero vector");
  }
  if (value.contains("target")) c.target = vec3(value["target"], join(path, "target"), -kMaxCoordinate, kMaxCoordinate);
  if (value.contains("fov_y_deg")) c.fov_y_deg = number(value["fov_y_deg"], join(path, "fov_y_deg"), 0.01, 179.0);
  if (value.contains("far")) c.far = number(value["far"], join(path, "far"), 1e-9, kMaxCoordinate);
  if (value.contains("projection")) {
    std::string p = string(value["projection"], join(path, "projection"));
    if (p == "perspective") c.projection = Projection::Perspective;
    else if (p == "orthographic") c.projection = Projection::Orthographic;
    else throw UserError(join(path, "projection"), "expected \"perspective\" or \"orthographic\", got \"" + p + "\"");
  }
  if (value.contains("height")) {
    if (c.projection != Projection::Orthographic)
      throw UserError(join(path, "height"), "only used with \"projection\": \"orthographic\"");
    c.ortho_height = number(value["height"], join(path, "height"), 1e-12, kMaxCoordinate);
  }
  return c;
}

ImageOptions parse_image(const json& value, const std::string& path) {
  require_object(value, path, {"width", "height", "format", "background", "samples", "channels", "png_compression",
                               "exr_compression"});
  ImageOptions im;
  if (value.contains("width")) im.width = static_cast<int>(integer(value["width"], join(path, "width"), 1, kMaxImageSide));
  if (value.contains("height")) im.height = static_cast<int>(integer(value["height"], join(path, "height"), 1, kMaxImageSide));
  if (static_cast<long long>(im.width) * im.height > kMaxPixels)
    throw UserError(join(path, "width"), std::to_string(im.width) + "x" + std::to_string(im.height) +
                                             " exceeds the limit of " + std::to_string(kMaxPixels) + " pixels");
  if (value.contains("format")) {
    std::string f = string(value["format"], join(path, "format"));
    if (f == "png") im.format = ImageFormat::Png;
    else if (f == "exr") im.format = ImageFormat::Exr;
    else throw UserError(join(path, "format"), "expected \"png\" or \"exr\", got \"" + f + "\"");
  }
  if (value.contains("samples")) {
    im.samples = static_cast<int>(integer(value["samples"], join(path, "samples"), 1, 16));
    if (im.samples != 1 && im.samples != 4 && im.samples != 9 && im.samples != 16)
      throw UserError(join(path, "samples"), "expected 1, 4, 9 or 16 (an n x n grid), got " + std::to_string(im.samples));
  }
  if (value.contains("background")) im.background = vec4(value["background"], join(path, "background"), 0.0, 1.0);
  parse_image_output(value, path, im);
  return im;
}

}  // namespace

GoldenThresholds parse_golden_thresholds(const json& value, const std::string& path) {
  require_object(value, path, {"fail", "failpercent", "hardfail"});
  GoldenThresholds t;
  if (value.contains("fail")) t.fail = number(value["fail"], join(path, "fail"), 0.0, 1e300);
  if (value.contains("failpercent")) t.failpercent = number(value["failpercent"], join(path, "failpercent"), 0.0, 100.0);
  if (value.contains("hardfail")) t.hardfail = number(value["hardfail"], join(path, "hardfail"), 0.0, 1e300);
  return t;
}

Scene parse_scene(const json& request) {
  // "golden" holds `tpps golden` thresholds; renders ignore it (so golden scenes render as is).
  require_object(request, "", {"solids", "camera", "image", "method", "method_options", "light", "golden"});
  if (request.contains("golden")) parse_golden_thresholds(request["golden"], "golden");
  Scene scene;
  if (!request.contains("solids")) throw UserError("solids", "required field is missing");
  const json& solids = request["solids"];
  if (!solids.is_array()) throw UserError("solids", "expected an array of solids, got " + describe(solids));
  if (solids.empty() || solids.size() > static_cast<std::size_t>(kMaxSolids))
    throw UserError("solids", "expected 1 to " + std::to_string(kMaxSolids) + " solids, got " + std::to_string(solids.size()));
  check_expression_budget(solids, "solids");
  for (std::size_t i = 0; i < solids.size(); ++i) scene.solids.push_back(parse_solid(solids[i], join("solids", i), i));
  check_scene_cost(scene.solids, "solids");  // each solid is within its limit; together too
  if (request.contains("camera")) scene.camera = parse_camera(request["camera"], "camera");
  if (request.contains("image")) scene.image = parse_image(request["image"], "image");
  if (request.contains("method")) scene.method = parse_method(request["method"], "method");
  if (request.contains("method_options")) scene.method_options = parse_method_options(request["method_options"], "method_options");
  check_tessellate_options(scene);
  if (request.contains("light")) {
    require_object(request["light"], "light", {"direction"});
    if (request["light"].contains("direction")) {
      glm::dvec3 d = vec3(request["light"]["direction"], "light.direction", -kMaxCoordinate, kMaxCoordinate);
      if (d.x == 0 && d.y == 0 && d.z == 0) throw UserError("light.direction", "must not be the zero vector");
      scene.light.direction = d;
    }
  }
  return scene;
}

IntersectRequest parse_intersect_request(const json& request) {
  require_object(request, "", {"solid", "segments", "method", "method_options"});
  IntersectRequest r;
  if (!request.contains("solid")) throw UserError("solid", "required field is missing");
  check_expression_budget(json::array({request["solid"]}), "solid");
  r.solid = parse_solid(request["solid"], "solid", 0);
  if (!request.contains("segments")) throw UserError("segments", "required field is missing");
  const json& segs = request["segments"];
  if (!segs.is_array()) throw UserError("segments", "expected an array of [[Px,Py,Pz],[Qx,Qy,Qz]], got " + describe(segs));
  if (segs.empty() || segs.size() > kMaxSegments)
    throw UserError("segments", "expected 1 to " + std::to_string(kMaxSegments) + " segments, got " + std::to_string(segs.size()));
  for (std::size_t i = 0; i < segs.size(); ++i) {
    const std::string path = join("segments", i);
    if (!segs[i].is_array() || segs[i].size() != 2)
      throw UserError(path, "expected [[Px,Py,Pz],[Qx,Qy,Qz]]");
    Segment s{vec3(segs[i][0], join(path, 0), -kMaxCoordinate, kMaxCoordinate),
              vec3(segs[i][1], join(path, 1), -kMaxCoordinate, kMaxCoordinate)};
    if (s.p == s.q) throw UserError(path, "P and Q are the same point: a segment needs length");
    r.segments.push_back(s);
  }
  if (request.contains("method")) r.method = parse_method(request["method"], "method");
  if (method_info(r.method).rasterized)
    throw UserError("method", "'" + to_string(r.method) +
                                  "' rasterizes camera images and cannot trace given segments; use a ray method (auto, newton, planes, march, ...)",
                    "not_renderable");
  if (request.contains("method_options")) r.method_options = parse_method_options(request["method_options"], "method_options");
  return r;
}

}  // namespace tpps

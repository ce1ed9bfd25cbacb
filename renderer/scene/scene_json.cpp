#include "renderer/scene/scene_json.h"

#include <cmath>
#include <regex>

#include "renderer/core/error.h"
#include "renderer/scene/json_fields.h"
#include "renderer/scene/presets.h"
#include "renderer/scene/request_fields.h"
#include "renderer/geometry/solid_checks.h"

namespace tpps {

using nlohmann::json;
using namespace json_fields;
using fields::check_object;
using fields::read_choice;
using fields::read_integer;
using fields::read_number;
using fields::read_vec3;
using fields::read_vec4;
namespace table = request_fields;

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
  const fields::Field& f = table::solid().field("points");
  if (!value.is_object()) throw UserError(path, "expected an object of named points, got " + describe(value));
  if (value.size() > f.max_items)
    throw UserError(path, "too many points: " + std::to_string(value.size()) + " (at most " +
                              std::to_string(f.max_items) + ")");
  static const std::regex name_re(f.key_pattern);
  for (const auto& [name, point] : value.items()) {
    if (!std::regex_match(name, name_re))
      throw UserError(join(path, name), "point names are identifiers (letters, digits, _; at most 32 characters)");
    solid.point_names.push_back(name);
    solid.points.push_back(vec3(point, join(path, name), f.item->minimum, f.item->maximum));
  }
}

void read_preset_solid(const json& value, const std::string& path, Solid& solid) {
  solid.preset = string(value["preset"], join(path, "preset"));
  const Preset* preset = find_preset(solid.preset);
  if (!preset) {
    const std::vector<std::string>& names = table::solid().field("preset").choices;
    std::string hint = nearest(solid.preset, names);
    std::string all;
    for (const std::string& n : names) all += (all.empty() ? "" : ", ") + n;
    throw UserError(join(path, "preset"), "unknown preset '" + solid.preset + "'" +
                                              (hint.empty() ? "" : "; did you mean '" + hint + "'?") + " (presets: " +
                                              all + ")");
  }
  const fields::Field& point = *table::solid().field("points").item;
  const std::vector<std::string>& names = *table::solid().case_keys("preset", solid.preset);  // its point names
  const json& points = value["points"];
  const std::string ppath = join(path, "points");
  if (!points.is_object()) throw UserError(ppath, "expected an object {\"A\": [x,y,z], ...}, got " + describe(points));
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::string& name = names[i];
    if (!points.contains(name)) throw UserError(join(ppath, name), "required point is missing");
    solid.point_names.push_back(name);
    solid.points.push_back(vec3(points[name], join(ppath, name), point.minimum, point.maximum));
    solid.weights.push_back(expr::parse(preset->weights[i]));
  }
  for (const auto& [name, unused] : points.items())
    if (std::find(names.begin(), names.end(), name) == names.end()) {
      std::string all;
      for (const std::string& n : names) all += (all.empty() ? "" : ", ") + n;
      throw UserError(join(ppath, name), "unknown point: preset '" + solid.preset + "' uses " + all);
    }
}

void read_weights_solid(const json& value, const std::string& path, Solid& solid) {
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
  check_object(table::solid(), value, path);  // keys; points; preset or weights
  Solid solid;
  if (value.contains("preset"))
    read_preset_solid(value, path, solid);
  else
    read_weights_solid(value, path, solid);
  solid.color = value.contains("color") ? read_vec3(table::solid(), value, path, "color") : default_color(index);
  check_points_span_3d(solid, path);
  if (solid.preset.empty()) check_weights_sum_to_one(solid, path);
  return solid;
}

namespace {

MethodOptions parse_method_options(const json& value, const std::string& path) {
  const fields::ObjectSpec& t = table::method_options();
  check_object(t, value, path);
  MethodOptions o;
  if (value.contains("delta")) o.delta = read_number(t, value, path, "delta");
  if (value.contains("max_iterations")) o.max_iterations = static_cast<int>(read_integer(t, value, path, "max_iterations"));
  if (value.contains("steps")) o.steps = static_cast<int>(read_integer(t, value, path, "steps"));
  if (value.contains("tessellation")) o.tessellation = static_cast<int>(read_integer(t, value, path, "tessellation"));
  if (value.contains("precision")) o.double_precision = t.field("precision").choices[read_choice(t, value, path, "precision")] == "double";
  return o;
}

// A rasterized method draws vertices_per_quad / 3 triangles for each of the 6 N² quads of
// every solid (bounded before any GL work), one sample per pixel.
void check_tessellate_options(const Scene& scene) {
  const MethodInfo& info = method_info(scene.method);
  if (!info.rasterized) return;
  const long long n = tessellation_for(scene.method, scene.method_options);
  const long long triangles = rasterized_triangles(scene.method, scene.method_options, scene.solids.size());
  if (triangles > kMaxTessellationTriangles)
    throw UserError("method_options.tessellation",
                    std::to_string(n) + " gives " + std::to_string(triangles) + " triangles for " +
                        std::to_string(scene.solids.size()) + " solid(s) (limit " +
                        std::to_string(kMaxTessellationTriangles) + "); use a smaller N");
  if (scene.image.samples != 1)
    throw UserError("image.samples", info.name + " rasterizes one sample per pixel; use 1 (or a ray method)");
}

CameraRequest parse_camera(const json& value, const std::string& path) {
  const fields::ObjectSpec& t = table::camera();
  check_object(t, value, path);  // keys; orbit or eye; up with eye; height with orthographic
  CameraRequest c;
  if (value.contains("orbit")) {
    const json& o = value["orbit"];
    const std::string opath = join(path, "orbit");
    check_object(table::orbit(), o, opath);
    if (o.contains("theta")) c.theta = read_number(table::orbit(), o, opath, "theta");
    if (o.contains("phi")) c.phi = read_number(table::orbit(), o, opath, "phi");
    if (o.contains("radius")) c.radius = read_number(table::orbit(), o, opath, "radius");
  }
  if (value.contains("eye")) {
    c.has_eye = true;
    c.eye = read_vec3(t, value, path, "eye");
  }
  if (value.contains("up")) {
    c.up = read_vec3(t, value, path, "up");
    if (glm::dvec3 u = c.up; u.x == 0 && u.y == 0 && u.z == 0) throw UserError(join(path, "up"), "must not be the zero vector");
  }
  if (value.contains("target")) c.target = read_vec3(t, value, path, "target");
  if (value.contains("fov_y_deg")) c.fov_y_deg = read_number(t, value, path, "fov_y_deg");
  if (value.contains("far")) c.far = read_number(t, value, path, "far");
  if (value.contains("projection"))
    c.projection = read_choice(t, value, path, "projection") == 0 ? Projection::Perspective : Projection::Orthographic;
  if (value.contains("height")) c.ortho_height = read_number(t, value, path, "height");
  return c;
}

ImageOptions parse_image(const json& value, const std::string& path) {
  const fields::ObjectSpec& t = table::image();
  check_object(t, value, path);
  ImageOptions im;
  if (value.contains("width")) im.width = static_cast<int>(read_integer(t, value, path, "width"));
  if (value.contains("height")) im.height = static_cast<int>(read_integer(t, value, path, "height"));
  if (static_cast<long long>(im.width) * im.height > kMaxPixels)
    throw UserError(join(path, "width"), std::to_string(im.width) + "x" + std::to_string(im.height) +
                                             " exceeds the limit of " + std::to_string(kMaxPixels) + " pixels");
  if (value.contains("format")) im.format = read_choice(t, value, path, "format") == 0 ? ImageFormat::Png : ImageFormat::Exr;
  if (value.contains("samples")) im.samples = static_cast<int>(read_integer(t, value, path, "samples"));
  if (value.contains("background")) im.background = read_vec4(t, value, path, "background");
  parse_image_output(value, path, im);
  return im;
}

}  // namespace

GoldenThresholds parse_golden_thresholds(const json& value, const std::string& path) {
  const fields::ObjectSpec& spec = table::golden();
  check_object(spec, value, path);
  GoldenThresholds t;
  if (value.contains("fail")) t.fail = read_number(spec, value, path, "fail");
  if (value.contains("failpercent")) t.failpercent = read_number(spec, value, path, "failpercent");
  if (value.contains("hardfail")) t.hardfail = read_number(spec, value, path, "hardfail");
  return t;
}

Scene parse_scene(const json& request) {
  // "golden" holds `tpps golden` thresholds; renders ignore it (so golden scenes render as is).
  check_object(table::scene(), request, "");  // keys; solids required
  if (request.contains("golden")) parse_golden_thresholds(request["golden"], "golden");
  Scene scene;
  const json& solids = request["solids"];
  const fields::Field& count = table::scene().field("solids");
  if (!solids.is_array()) throw UserError("solids", "expected an array of solids, got " + describe(solids));
  if (solids.size() < count.min_items || solids.size() > count.max_items)
    throw UserError("solids", "expected " + std::to_string(count.min_items) + " to " + std::to_string(count.max_items) +
                                  " solids, got " + std::to_string(solids.size()));
  check_expression_budget(solids, "solids");
  for (std::size_t i = 0; i < solids.size(); ++i) scene.solids.push_back(parse_solid(solids[i], join("solids", i), i));
  check_scene_cost(scene.solids, "solids");  // each solid is within its limit; together too
  if (request.contains("camera")) scene.camera = parse_camera(request["camera"], "camera");
  if (request.contains("image")) scene.image = parse_image(request["image"], "image");
  if (request.contains("method")) scene.method = parse_method(request["method"], "method");
  if (request.contains("method_options")) scene.method_options = parse_method_options(request["method_options"], "method_options");
  check_tessellate_options(scene);
  if (request.contains("light")) {
    check_object(table::light(), request["light"], "light");
    if (request["light"].contains("direction")) {
      glm::dvec3 d = read_vec3(table::light(), request["light"], "light", "direction");
      if (d.x == 0 && d.y == 0 && d.z == 0) throw UserError("light.direction", "must not be the zero vector");
      scene.light.direction = d;
    }
  }
  return scene;
}

IntersectRequest parse_intersect_request(const json& request) {
  check_object(table::intersect(), request, "");  // keys; solid and segments required
  IntersectRequest r;
  check_expression_budget(json::array({request["solid"]}), "solid");
  r.solid = parse_solid(request["solid"], "solid", 0);
  const json& segs = request["segments"];
  const fields::Field& count = table::intersect().field("segments");
  const fields::Field& end = *count.item->item;  // P or Q
  if (!segs.is_array()) throw UserError("segments", "expected an array of [[Px,Py,Pz],[Qx,Qy,Qz]], got " + describe(segs));
  if (segs.size() < count.min_items || segs.size() > count.max_items)
    throw UserError("segments", "expected " + std::to_string(count.min_items) + " to " + std::to_string(count.max_items) +
                                    " segments, got " + std::to_string(segs.size()));
  for (std::size_t i = 0; i < segs.size(); ++i) {
    const std::string path = join("segments", i);
    if (!segs[i].is_array() || segs[i].size() != 2)
      throw UserError(path, "expected [[Px,Py,Pz],[Qx,Qy,Qz]]");
    Segment s{vec3(segs[i][0], join(path, 0), end.minimum, end.maximum), vec3(segs[i][1], join(path, 1), end.minimum, end.maximum)};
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

#include "renderer/scene/request_fields.h"

#include "renderer/expr/expr.h"
#include "renderer/scene/image_options.h"
#include "renderer/scene/json_fields.h"
#include "renderer/scene/methods.h"
#include "renderer/scene/presets.h"
#include "renderer/scene/scene_json.h"

namespace tpps::request_fields {

using namespace fields;
using json_fields::kMaxCoordinate;

namespace {
constexpr const char* kName = "[A-Za-z_][A-Za-z0-9_]{0,31}";  // a point name (an identifier)

// A table with no rules yet (aggregate initialisation would leave members unnamed).
ObjectSpec make(std::string name, std::string description, std::vector<Field> fields = {}) {
  ObjectSpec s;
  s.name = std::move(name), s.description = std::move(description), s.fields = std::move(fields);
  return s;
}

Field point(std::string name, std::string description) {
  return vector(std::move(name), 3, -kMaxCoordinate, kMaxCoordinate, std::move(description));
}

std::vector<std::string> method_names() {
  std::vector<std::string> names;
  for (const MethodInfo& m : methods()) names.push_back(m.name);
  return names;
}

std::vector<std::string> preset_names() {
  std::vector<std::string> names;
  for (const Preset& p : presets()) names.push_back(p.name);
  return names;
}

Field method_field() {
  return text("method", method_names(),
              "how rays meet the solids (api.md, Methods); a method not built here is answered 422");
}
}  // namespace

const ObjectSpec& solid() {
  static const ObjectSpec spec = [] {
    ObjectSpec s = make("Solid", "One solid M(u,v,w) = sum of P_i f_i(u,v,w): a preset, or named points with weight expressions.");
    Field expression = text("", {}, "an expression in u, v, w (api.md, Weight expressions)");
    expression.max_length = expr::kMaxExpressionBytes;
    Field weights = map("weights", expression, kName, kMaxPointsPerSolid,
                        "the weight of each point; one may be omitted (1 minus the others)");
    s.fields = {text("preset", preset_names(), "a named solid whose weights are given (GET /v1/presets)"),
                map("points", point("", "[x, y, z]"), kName, kMaxPointsPerSolid,
                    "the control points by name; with a preset, exactly its point names"),
                weights, vector("color", 3, 0.0, 1.0, "RGB in [0, 1]")};
    s.required = {"points"};
    s.one_of = {{"preset", "weights"}};
    for (const Preset& p : presets()) s.cases.push_back({"preset", p.name, "points", p.point_names});
    return s;
  }();
  return spec;
}

const ObjectSpec& orbit() {
  static const ObjectSpec spec = make("Orbit", "A camera on a sphere around the target (angles in radians).",
                               {number("theta", -1e6, 1e6, "azimuth"), number("phi", -1e6, 1e6, "polar angle from +y"),
                                number("radius", 1e-12, kMaxCoordinate, "distance from the target")});
  return spec;
}

const ObjectSpec& camera() {
  static const ObjectSpec spec = [] {
    ObjectSpec s = make("Camera", "Where the image is seen from (api.md, CAMERA); by default it frames the solids.");
    s.fields = {object("orbit", orbit(), "orbit camera"),
                point("eye", "camera position"),
                point("target", "the point looked at"),
                point("up", "up direction (with eye)"),
                number("fov_y_deg", 0.01, 179.0, "vertical field of view in degrees"),
                number("far", 1e-9, kMaxCoordinate, "far clipping distance"),
                text("projection", {"perspective", "orthographic"}, "projection"),
                number("height", 1e-12, kMaxCoordinate, "orthographic view height")};
    s.exclusive = {{"orbit", "eye"}};
    s.dependencies = {{"up", "eye", "", " (the orbit camera's up is +y)"}, {"height", "projection", "orthographic", ""}};
    return s;
  }();
  return spec;
}

const ObjectSpec& image() {
  static const ObjectSpec spec = [] {
    ObjectSpec s = make("Image", "The output image (api.md, Outputs); width x height at most 16777216 pixels and the server's --max-pixels.");
    Field samples = integer("samples", 1, 16, "anti-aliasing samples per pixel (an n x n grid)");
    samples.int_choices = {1, 4, 9, 16};
    Field channels = array("channels", text("", image_channel_names(), "a channel"), 1, 0,
                           "EXR channels to write (a PNG holds exactly R, G, B, A)");
    channels.unique = true;
    s.fields = {integer("width", 1, kMaxImageSide, "pixels"),
                integer("height", 1, kMaxImageSide, "pixels"),
                text("format", {"png", "exr"}, "png (8-bit RGBA) or exr (float channels); default png, or as Accept asks"),
                vector("background", 4, 0.0, 1.0, "RGBA in [0, 1]"),
                samples,
                channels,
                text("png_compression", {"fast", "small"}, "PNG deflate effort"),
                text("exr_compression", {"none", "rle", "zips", "zip", "piz"}, "EXR compression (lossless)")};
    return s;
  }();
  return spec;
}

const ObjectSpec& method_options() {
  static const ObjectSpec spec = [] {
    ObjectSpec s = make("MethodOptions", "Tuning of the methods (api.md, Methods).");
    s.fields = {number("delta", 1e-12, 0.5, "finite-difference step (newton-fd)"),
                integer("max_iterations", 1, kMaxIterations, "Newton iterations"),
                integer("steps", 2, 4096, "march steps"),
                integer("tessellation", 1, kMaxTessellation, "quads per face side (tessellate: default 32; raster-newton: picked per frame from 8, 12, 16)"),
                text("precision", {"float", "double"}, "shader arithmetic")};
    return s;
  }();
  return spec;
}

const ObjectSpec& light() {
  static const ObjectSpec spec = make("Light", "A directional light.", {point("direction", "towards the light; not zero")});
  return spec;
}

const ObjectSpec& golden() {
  static const ObjectSpec spec = make("Golden", "`tpps golden` thresholds (a render ignores them).",
                               {number("fail", 0.0, 1e300, "per-pixel difference that fails"),
                                number("failpercent", 0.0, 100.0, "percent of pixels that may fail"),
                                number("hardfail", 0.0, 1e300, "difference that fails any pixel")});
  return spec;
}

const ObjectSpec& mesh_options() {
  static const ObjectSpec spec = [] {
    Field tolerance = number("tolerance", 0.0, kMaxCoordinate, "largest distance of the mesh from the surface");
    tolerance.positive = true;
    return make("MeshOptions", "How the boundary is meshed (api.md, Mesh export).",
                      {tolerance, text("format", {"stl", "obj", "ply", "glb"}, "the file format (default stl)")});
  }();
  return spec;
}

const ObjectSpec& scene() {
  static const ObjectSpec spec = [] {
    ObjectSpec s = make("Scene", "A render request (api.md, Render request).");
    s.fields = {array("solids", object("", solid(), "a solid"), 1, kMaxSolids, "the solids, 1 to 64"),
                object("camera", camera(), "the camera"),
                object("image", image(), "the output image"),
                method_field(),
                object("method_options", method_options(), "method tuning"),
                object("light", light(), "the light"),
                object("golden", golden(), "golden-test thresholds")};
    s.required = {"solids"};
    return s;
  }();
  return spec;
}

const ObjectSpec& mesh_request() {
  static const ObjectSpec spec = [] {
    ObjectSpec s = scene();
    s.name = "MeshRequest";
    s.description = "A scene plus how to mesh it.";
    s.fields.push_back(object("mesh", mesh_options(), "mesh options"));
    return s;
  }();
  return spec;
}

const ObjectSpec& intersect() {
  static const ObjectSpec spec = [] {
    ObjectSpec s = make("IntersectRequest", "Segments against one solid (api.md, Intersect request and answer).");
    s.fields = {object("solid", solid(), "the solid"),
                array("segments", array("", point("", "[x, y, z]"), 2, 2, "[P, Q]: from P to Q (P != Q)"), 1, kMaxSegments,
                      "the segments"),
                method_field(),
                object("method_options", method_options(), "method tuning")};
    s.required = {"solid", "segments"};
    return s;
  }();
  return spec;
}

nlohmann::json request_schemas(const std::string& ref_prefix) {
  nlohmann::json out = nlohmann::json::object();
  for (const ObjectSpec* s : {&scene(), &solid(), &camera(), &orbit(), &image(), &method_options(), &light(), &golden(),
                              &mesh_options(), &mesh_request(), &intersect()})
    out[s->name] = json_schema(*s, ref_prefix);
  return out;
}

}  // namespace tpps::request_fields

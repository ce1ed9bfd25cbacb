#pragma once
// The validated scene: plain values, produced by parse_scene() (scene_json.cpp).
// Nothing downstream re-validates: every field here is in range.
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "renderer/expr/expr.h"
#include "renderer/scene/image_options.h"
#include "renderer/scene/methods.h"

namespace tpps {

/// One solid M(u,v,w) = Σ points[i]·weights[i](u,v,w), Σ weights ≡ 1.
struct Solid {
  std::string preset;                    // preset name, empty for a weights-defined solid
  std::vector<std::string> point_names;  // e.g. A, B, C, D
  std::vector<glm::dvec3> points;        // same order as point_names
  std::vector<expr::NodePtr> weights;    // same order; omitted weight already filled in
  glm::dvec3 color{0.8, 0.8, 0.8};
};

enum class Projection { Perspective, Orthographic };

/// The camera as requested; resolve_camera() (camera.h) fills in the defaults.
struct CameraRequest {
  bool has_eye = false;                  // eye/target/up form instead of orbit
  double theta = 0.785398163397448;      // orbit angles (radians), the paper's formula
  double phi = 1.0471975511965976;
  std::optional<double> radius;
  glm::dvec3 eye{0.0};
  glm::dvec3 up{0.0, 1.0, 0.0};
  std::optional<glm::dvec3> target;
  double fov_y_deg = 53.13010235415598;  // 2·atan(0.5): the paper's focal length 1
  std::optional<double> far;
  Projection projection = Projection::Perspective;
  std::optional<double> ortho_height;
};

enum class ImageFormat { Png, Exr };

struct ImageOptions {
  int width = 640;
  int height = 480;
  ImageFormat format = ImageFormat::Png;
  glm::dvec4 background{0.0, 0.0, 0.0, 0.0};
  int samples = 1;  // rays per pixel: 1, 4, 9, 16 (stratified n x n); alpha = coverage
  unsigned channels = kChAll;  // EXR: ImageChannel bits (PNG: always R G B A)
  PngCompression png_compression = PngCompression::Fast;
  ExrCompression exr_compression = ExrCompression::Zips;
};

/// Numeric knobs of the methods (the paper's constants as defaults).
struct MethodOptions {
  double delta = 1e-3;
  int max_iterations = 100;
  int steps = 64;  // march: samples along the segment inside the solid's bounds
  int tessellation = 0;  // rasterized methods: each face cut into N x N quads; 0 = the method's default
  bool double_precision = false;  // "precision": "double": planes clips in fp64 (GL 4.0)
};

/// N of a rasterized method's grid: method_options.tessellation when given, else the
/// method's default (tessellate 32, raster-newton 8; methods.cpp). raster-newton's plan picks
/// its own when none is given (raster_newton_grid, renderer/plan/raster_growth.h); 8 is the
/// least it picks, which the triangle limit of a request is checked with.
int tessellation_for(Method method, const MethodOptions& options);
/// Triangles a rasterized method draws for `solids` solids: 2·vertices_per_quad·N² each (6
/// faces of N² quads; raster-newton's quads carry their growth rectangles), for the limit
/// kMaxTessellationTriangles (scene_json.h).
long long rasterized_triangles(Method method, const MethodOptions& options, std::size_t solids);

struct Light {
  std::optional<glm::dvec3> direction;  // direction the light travels; default: from the eye
};

/// A render request.
struct Scene {
  std::vector<Solid> solids;
  CameraRequest camera;
  ImageOptions image;
  Method method = Method::Auto;
  MethodOptions method_options;
  Light light;
};

/// A segment P→Q (t ∈ [0,1]) for the intersect request.
struct Segment {
  glm::dvec3 p{0.0}, q{0.0};
};

/// An intersect request: one solid, many segments.
struct IntersectRequest {
  Solid solid;
  std::vector<Segment> segments;
  Method method = Method::Auto;
  MethodOptions method_options;
};

/// Stable names used in JSON.
std::string to_string(ImageFormat format);

}  // namespace tpps

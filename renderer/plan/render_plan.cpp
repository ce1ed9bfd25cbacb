#include "renderer/plan/render_plan.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <glm/geometric.hpp>

#include "renderer/core/error.h"
#include "renderer/geometry/face_planes.h"
#include "renderer/plan/raster_cull.h"
#include "renderer/plan/raster_growth.h"
#include "renderer/plan/shader_codegen.h"
#include "renderer/plan/shader_interface.h"
#include "renderer/geometry/screen_footprint.h"
#include "renderer/geometry/solid_checks.h"

namespace tpps {

namespace {

// raster-newton's draw of a solid traced by the closed form, the convex polygon of its 8
// corners' images (hull_vertex, raster_newton.vert.glsl): a fan of at most 6 triangles (3
// vertices each), then a rectangle of 6 vertices growing each of its at most 8 edges.
constexpr int kHullVertices = 6 * 3 + 8 * 6;

UniformValue floats(std::string name, int components, std::vector<float> values) {
  UniformValue u;
  u.name = std::move(name);
  u.components = components;
  u.floats = std::move(values);
  return u;
}

UniformValue doubles(std::string name, int components, std::vector<double> values) {
  UniformValue u;
  u.name = std::move(name);
  u.is_double = true;
  u.components = components;
  u.doubles = std::move(values);
  return u;
}

UniformValue ints(std::string name, int components, std::vector<int> values) {
  UniformValue u;
  u.name = std::move(name);
  u.is_int = true;
  u.components = components;
  u.ints = std::move(values);
  return u;
}

std::vector<float> vec3f(const glm::dvec3& v) {
  return {static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z)};
}

void append(std::vector<float>& out, const glm::dvec3& v) {
  out.push_back(static_cast<float>(v.x));
  out.push_back(static_cast<float>(v.y));
  out.push_back(static_cast<float>(v.z));
}

// What the program of `method` needs, and the uniforms that go with it. Coordinates are
// shifted by `origin` and divided by `scale` (in double, before rounding to float): the
// program sees the scene's bounds centred and about one unit in size, so float32 keeps its
// digits and its range for scenes far from (0,0,0) and for solids of any size (t, u v w and
// normals do not change under this similarity; Z is scaled back by u_length_unit).
// newton-fd keeps world coordinates, as in the paper.
struct Program {
  ShaderFeatures features;
  glm::dvec3 origin{0.0};
  double scale = 1.0;
  /// A world point in the program's coordinates.
  glm::dvec3 local(const glm::dvec3& x) const { return (x - origin) / scale; }
  /// Per solid, the corners of a convex set holding all it can hit (screen footprint).
  std::vector<std::vector<glm::dvec3>> hit_shapes;
  std::vector<UniformValue> uniforms;
};

// `solid_methods`: per solid, the method that traces it (all `method` unless auto chose per
// solid: planes for the certified convex faceted ones, newton for the others). `frame_of`:
// the solids whose bounds give the program's frame (default: `facts`; a program of some of a
// scene's solids takes the whole scene's, so every program rounds the pixel rays alike).
Program build_program(const std::vector<Solid>& solids, const std::vector<const SolidFacts*>& facts, Method method,
                      const std::vector<Method>& solid_methods, const MethodOptions& options,
                      const std::string& solids_path, bool single, ShaderFeatures variant,
                      const std::vector<const SolidFacts*>* frame_of = nullptr) {
  Program prog;
  prog.features = std::move(variant);
  ShaderFeatures& f = prog.features;
  const auto any = [&](bool (*pred)(Method)) { return std::any_of(solid_methods.begin(), solid_methods.end(), pred); };
  const bool fd = method == Method::NewtonFd;
  const bool any_planes = any([](Method m) { return m == Method::Planes; });
  const bool any_curved = any([](Method m) { return method_reads_face_bounds(m); });
  if (std::any_of(solid_methods.begin(), solid_methods.end(), [&](Method m) { return m != solid_methods.front(); }))
    f.solid_methods = solid_methods;  // several methods in one program: codegen dispatches per solid
  f.derivatives = !fd;
  // Bounding boxes skip the solver for rays that miss them; the planes clip needs no such
  // test (a ray that misses the polytope leaves the plane loop early anyway).
  f.bounds = !fd && any([](Method m) { return m != Method::Planes; });
  std::vector<Bounds> bounds;
  glm::dvec3 lo(INFINITY), hi(-INFINITY);
  for (const SolidFacts* sf : facts) bounds.push_back(sf->bounds);
  for (const SolidFacts* sf : frame_of ? *frame_of : facts) {  // the frame: these solids' bounds
    lo = glm::min(lo, sf->bounds.lo);
    hi = glm::max(hi, sf->bounds.hi);
  }
  if (!fd) {
    prog.origin = 0.5 * (lo + hi);
    const glm::dvec3 extent = hi - lo;
    const double size = std::max({extent.x, extent.y, extent.z});
    if (std::isfinite(size) && size > 0.0) prog.scale = size;
  }
  std::vector<const FaceAnalysis*> faces;
  for (const SolidFacts* sf : facts) faces.push_back(&sf->faces);
  if (any_curved) {
    f.curved_flags = true;
    f.face_bounds = true;
    for (const FaceAnalysis* a : faces) {
      f.curved.push_back(!a->convex_faceted);
      f.collapsed.push_back(std::any_of(std::begin(a->face_degenerate), std::end(a->face_degenerate),
                                        [](bool d) { return d; }));
    }
  }
  std::vector<double> planes;
  std::vector<int> plane_faces;
  if (options.double_precision && (method != Method::Planes || any_curved))
    throw UserError("method_options.precision",
                    "\"double\" is implemented for planes (the closed form); " + to_string(method) +
                        " evaluates the weight expressions, and GLSL has no fp64 sin, cos, exp or pow",
                    "not_renderable");
  if (method == Method::RasterNewton && any_planes)  // drawn as hulls (raster_newton.vert.glsl)
    for (Method m : solid_methods) f.hull_solids.push_back(m == Method::Planes);
  if (any_planes) {
    f.planes = true;
    f.fp64 = options.double_precision;
    for (std::size_t i = 0; i < solids.size(); ++i) {
      if (solid_methods[i] != Method::Planes) {
        f.plane_counts.push_back(0);
        continue;
      }
      if (!faces[i]->convex_faceted)
        throw UserError(single ? solids_path : solids_path + "[" + std::to_string(i) + "]",
                        "planes needs a convex faceted solid: " + faces[i]->reason, "not_renderable");
      f.plane_counts.push_back(faces[i]->planes.size());
      for (const FacePlane& p : faces[i]->planes) {
        planes.insert(planes.end(), {p.normal.x, p.normal.y, p.normal.z, (p.offset - glm::dot(p.normal, prog.origin)) / prog.scale});
        plane_faces.push_back(p.face);
      }
    }
    if (f.fp64) {
      prog.uniforms.push_back(doubles("u_planes", 4, std::move(planes)));
    } else {
      prog.uniforms.push_back(floats("u_planes", 4, std::vector<float>(planes.begin(), planes.end())));
    }
    prog.uniforms.push_back(ints("u_plane_face", 1, std::move(plane_faces)));
  }
  // What each solid's program can hit (its polytope, or its box), for the screen footprint of
  // a ray method's tiles; a rasterized method draws its triangles instead.
  if ((f.bounds || f.planes) && !method_info(method).rasterized)
    for (std::size_t i = 0; i < solids.size(); ++i)
      prog.hit_shapes.push_back(solid_methods[i] == Method::Planes ? polytope_corners(faces[i]->planes, bounds[i])
                                                                     : bounds[i].corners());
  std::vector<float> points, colors, blo, bhi;
  for (std::size_t i = 0; i < solids.size(); ++i) {
    for (const glm::dvec3& p : solids[i].points) append(points, prog.local(p));
    append(colors, solids[i].color);
    append(blo, prog.local(bounds[i].lo));
    append(bhi, prog.local(bounds[i].hi));
  }
  prog.uniforms.push_back(floats("u_points", 3, std::move(points)));
  prog.uniforms.push_back(floats("u_colors", 3, std::move(colors)));
  if (f.bounds) {
    prog.uniforms.push_back(floats("u_bounds_lo", 3, std::move(blo)));
    prog.uniforms.push_back(floats("u_bounds_hi", 3, std::move(bhi)));
  }
  if (f.face_bounds) {  // per parameter face, so a face system whose box the ray misses is skipped
    std::vector<float> flo, fhi;
    for (std::size_t i = 0; i < facts.size(); ++i) {
      const SolidFacts* sf = facts[i];
      if (!method_reads_face_bounds(solid_methods[i])) {  // never read: the solid's own box
        for (int face = 0; face < 6; ++face) {
          append(flo, prog.local(sf->bounds.lo));
          append(fhi, prog.local(sf->bounds.hi));
        }
        continue;
      }
      if (!sf->face_bounds) throw InternalError("resolve_scene sampled no face bounds for " + to_string(solid_methods[i]));
      for (const Bounds& b : *sf->face_bounds) {
        append(flo, prog.local(b.lo));
        append(fhi, prog.local(b.hi));
      }
    }
    prog.uniforms.push_back(floats("u_face_lo", 3, std::move(flo)));
    prog.uniforms.push_back(floats("u_face_hi", 3, std::move(fhi)));
  }
  return prog;
}

void add_method_uniforms(const MethodOptions& o, std::vector<UniformValue>& out) {
  out.push_back(floats("u_delta", 1, {static_cast<float>(o.delta)}));
  out.push_back(ints("u_max_iterations", 1, {o.max_iterations}));
  out.push_back(ints("u_march_steps", 1, {o.steps}));
}

// Tiles of roughly equal cost (tens of ms on llvmpipe at most): a cheap method's frame
// splits into fewer, so less time goes to waiting between tiles.
int tile_size_for(Method method) {
  switch (method) {
    case Method::Planes: return 2048;
    case Method::Newton: return 512;
    default: return 256;
  }
}

// The fragment GLSL a request compiles, at most kMaxProgramBytes: compile time grows with it
// (57 KiB: ~15 s on llvmpipe). Throws UserError (solids, not_renderable) beyond it.
void check_program_size(std::size_t bytes) {
  constexpr std::size_t kMaxProgramBytes = 96u << 10;
  if (bytes > kMaxProgramBytes)
    throw UserError("solids", "the weight expressions generate " + std::to_string(bytes >> 10) + " KiB of GLSL (limit " +
                                  std::to_string(kMaxProgramBytes >> 10) + " KiB); simplify them",
                    "not_renderable");
}

void set_program(RenderPlan& plan, const std::vector<Solid>& solids, Method method, const Program& prog,
                 const gl::StopToken& stop) {
  plan.method = method;
  plan.fragment_source = assemble_fragment_program(solids, method, prog.features, stop);
  check_program_size(plan.fragment_source.size());
  plan.vertex_source = vertex_program(solids, method, prog.features, stop);
  plan.rasterized = method_info(method).rasterized;
  plan.program_key = source_hash(plan.vertex_source + '\0' + plan.fragment_source);
  plan.frame_origin = prog.origin;
  plan.frame_scale = prog.scale;
  plan.uniforms.insert(plan.uniforms.end(), prog.uniforms.begin(), prog.uniforms.end());
}

}  // namespace

namespace {
RenderPlan plan_program(const ResolvedScene& resolved, unsigned outputs, const gl::StopToken& stop,
                        const std::vector<const SolidFacts*>* frame_of);

// A rasterized scene of polished and hull solids (auto): one program for each kind, in the
// frame of the whole scene. The polished solids' plan carries the hulls' in more_programs.
RenderPlan plan_groups(const ResolvedScene& resolved, unsigned outputs, const gl::StopToken& stop) {
  std::vector<const SolidFacts*> all;
  for (const SolidFacts& f : resolved.facts) all.push_back(&f);
  std::vector<int> program_of, local;
  std::array<ResolvedScene, 2> sub;  // 0: polished by raster-newton, 1: hulls clipped by planes
  for (std::size_t i = 0; i < resolved.facts.size(); ++i) {
    const int g = resolved.solid_methods[i] == Method::Planes ? 1 : 0;
    program_of.push_back(g);
    local.push_back(static_cast<int>(sub[g].scene.solids.size()));
    sub[g].scene.solids.push_back(resolved.scene.solids[i]);
    sub[g].facts.push_back(resolved.facts[i]);
    sub[g].solid_methods.push_back(resolved.solid_methods[i]);
  }
  std::array<RenderPlan, 2> plans;
  for (int g = 0; g < 2; ++g) {
    std::vector<Solid> solids = std::move(sub[g].scene.solids);
    sub[g].scene = resolved.scene;
    sub[g].scene.solids = std::move(solids);
    sub[g].method = resolved.method;
    sub[g].camera = resolved.camera;
    plans[g] = plan_program(sub[g], outputs, stop, &all);
  }
  check_program_size(plans[0].fragment_source.size() + plans[1].fragment_source.size());  // both compile
  RenderPlan plan = std::move(plans[0]);
  plan.more_programs.push_back(std::move(plans[1]));
  plan.solid_program = std::move(program_of);
  plan.solid_local = std::move(local);
  return plan;
}
}  // namespace

std::vector<VertexRange> face_grid_ranges(int per_face, const bool (&skipped)[6]) {
  std::vector<VertexRange> ranges;
  for (int face = 0; face < 6; ++face) {
    if (skipped[face]) continue;
    if (!ranges.empty() && ranges.back().first + ranges.back().count == face * per_face)
      ranges.back().count += per_face;  // the run goes on
    else
      ranges.push_back({face * per_face, per_face});
  }
  return ranges;
}

RenderPlan plan_render(const ResolvedScene& resolved, unsigned outputs, const gl::StopToken& stop) {
  const auto& m = resolved.solid_methods;
  if (resolved.method == Method::RasterNewton && std::count(m.begin(), m.end(), Method::Planes) > 0 &&
      std::count(m.begin(), m.end(), Method::Planes) < static_cast<long>(m.size()))
    return plan_groups(resolved, outputs, stop);
  return plan_program(resolved, outputs, stop, nullptr);
}

namespace {
RenderPlan plan_program(const ResolvedScene& resolved, unsigned outputs, const gl::StopToken& stop,
                        const std::vector<const SolidFacts*>* frame_of) {
  RenderPlan plan;
  const Scene& scene = resolved.scene;
  const Method method = resolved.method;
  const ResolvedCamera& cam = resolved.camera;
  gl::throw_if_stopped(stop);
  ShaderFeatures variant;
  variant.orthographic = cam.projection == Projection::Orthographic;
  // Only newton reads ENDS_MAY_BE_INSIDE: other programs keep one text for every camera.
  if (method == Method::Newton) variant.ends_may_be_inside = false;
  for (const SolidFacts& sf : resolved.facts) {
    if (method != Method::Newton) break;
    const Bounds& b = sf.bounds;
    variant.ends_may_be_inside = variant.ends_may_be_inside || segment_ends_may_lie_in(cam, b.lo, b.hi);
  }
  variant.samples_per_axis = static_cast<int>(std::lround(std::sqrt(double(scene.image.samples))));
  variant.want_params = (outputs & (kOutEntry | kOutExit)) != 0;
  variant.write_data = (outputs & (kOutDepth | kOutNormal | kOutEntry | kOutExit | kOutZ)) != 0;
  variant.write_intervals = (outputs & kOutIntervals) != 0;
  variant.exit_pass = method_info(method).rasterized && draws_exit_pass(outputs);
  variant.want_normal = (outputs & (kOutColor | kOutColor8 | kOutColorHalf | kOutNormal)) != 0;  // shading or N
  variant.color_unorm8 = (outputs & kOutColor8) != 0;
  variant.color_half = (outputs & kOutColorHalf) != 0 && !variant.color_unorm8;
  std::vector<const SolidFacts*> facts;
  for (const SolidFacts& sf : resolved.facts) facts.push_back(&sf);
  Program prog = build_program(scene.solids, facts, method, resolved.solid_methods, scene.method_options, "solids",
                               false, variant, frame_of);
  set_program(plan, scene.solids, method, prog, stop);
  plan.width = scene.image.width;
  plan.height = scene.image.height;
  // Every solid adds its faces to each pixel's work: a tile of many solids is cut smaller,
  // so no single tile (which cannot be interrupted) holds the render thread for long.
  // A solid traced by the closed form costs about a quarter of one traced by newton (their
  // tile sizes, 2048 and 512).
  double solid_cost = 0.0;
  for (Method m : resolved.solid_methods) solid_cost += m == Method::Planes && method != Method::Planes ? 0.25 : 1.0;
  plan.tile_size = std::max<int>(4, static_cast<int>(tile_size_for(method) / variant.samples_per_axis /
                                                     std::max(1.0, solid_cost)));
  plan.outputs = outputs;
  plan.flip_rows = true;
  if (!prog.hit_shapes.empty() && !plan.rasterized) plan.footprint = screen_footprint(cam, prog.hit_shapes);
  if (plan.footprint && prog.hit_shapes.size() > 1) {  // the convex hull of solids apart shades the gaps
    std::vector<ScreenFootprint> parts;
    double covered = 0.0;
    bool each = true;
    for (const std::vector<glm::dvec3>& shape : prog.hit_shapes) {
      std::optional<ScreenFootprint> part = screen_footprint(cam, {shape});
      if (!part) {  // cannot happen when the whole has one; keep the whole then
        each = false;
        break;
      }
      if (part->polygon.size() < 3 || part->rect.empty()) continue;  // nothing of it on screen
      covered += part->area();
      parts.push_back(std::move(*part));
    }
    if (each && covered < 0.7 * plan.footprint->area()) plan.footprint_parts = std::move(parts);
  }
  auto& u = plan.uniforms;
  u.push_back(ints("u_size", 2, {plan.width, plan.height}));
  u.push_back(floats("u_eye", 3, vec3f(prog.local(cam.eye))));
  u.push_back(floats("u_forward", 3, vec3f(cam.forward)));
  u.push_back(floats("u_right", 3, vec3f(cam.right)));
  u.push_back(floats("u_up", 3, vec3f(cam.up)));
  // Perspective extents are slopes (at distance 1); orthographic ones are lengths.
  const double extent_unit = variant.orthographic ? prog.scale : 1.0;
  u.push_back(floats("u_extent", 2, {static_cast<float>(cam.extent_x / extent_unit),
                                     static_cast<float>(cam.extent_y / extent_unit)}));
  u.push_back(floats("u_far", 1, {static_cast<float>(cam.far / prog.scale)}));
  u.push_back(floats("u_length_unit", 1, {static_cast<float>(prog.scale)}));
  const glm::dvec4& bg = scene.image.background;
  u.push_back(floats(shader::kBackground, 4, {float(bg.r), float(bg.g), float(bg.b), float(bg.a)}));
  // Default light: from the upper left, behind the eye.
  glm::dvec3 light = glm::normalize(
      scene.light.direction.value_or(cam.forward + 0.45 * cam.right - 0.6 * cam.up));
  u.push_back(floats("u_light_dir", 3, vec3f(light)));
  add_method_uniforms(scene.method_options, u);
  if (plan.rasterized) {
    const int n = method == Method::RasterNewton ? raster_newton_grid(resolved, scene.method_options.tessellation)
                                                 : tessellation_for(method, scene.method_options);
    u.push_back(ints("u_tessellation", 1, {n}));
    for (std::size_t s = 0; s < resolved.solid_methods.size(); ++s) {  // the faces with area (N² quads each), or a hull's 56 corner triples
      const bool hull = method == Method::RasterNewton && resolved.solid_methods[s] == Method::Planes;
      plan.solid_draws.push_back(hull ? std::vector<VertexRange>{{0, kHullVertices}}
                                      : face_grid_ranges(method_info(method).vertices_per_quad * n * n,
                                                         resolved.facts[s].faces.face_degenerate));
      plan.solid_entry_only.push_back(hull);
    }
    if (method == Method::RasterNewton) {
      u.push_back(floats("u_grow", 2, raster_growth_ndc(resolved, n)));
      u.push_back(ints("u_cull", 4, raster_cull_masks(resolved, stop)));
    }
  }
  return plan;
}

}  // namespace

RenderPlan plan_intersect(const ResolvedIntersect& resolved, const gl::StopToken& stop) {
  RenderPlan plan;
  const IntersectRequest& request = resolved.request;
  const std::vector<Solid> solids{request.solid};
  const Method method = resolved.method;
  gl::throw_if_stopped(stop);
  if (method_info(method).rasterized)
    throw UserError("method", to_string(method) + " rasterizes camera images and cannot trace given segments",
                    "not_renderable");
  ShaderFeatures variant;
  variant.segment_mode = true;
  variant.want_normal = false;
  Program prog = build_program(solids, {&resolved.facts}, method, {method}, request.method_options, "solid", true,
                               variant);
  set_program(plan, solids, method, prog, stop);
  const int n = static_cast<int>(request.segments.size());
  plan.width = std::min(n, 1024);
  plan.height = (n + plan.width - 1) / plan.width;
  plan.flip_rows = false;
  plan.outputs = kOutDepth | kOutNormal | kOutEntry | kOutExit | kOutIntervals;
  plan.segment_p.assign(static_cast<std::size_t>(plan.width) * plan.height * 4, 0.0f);
  plan.segment_q = plan.segment_p;
  for (int i = 0; i < n; ++i) {
    auto p = vec3f(prog.local(request.segments[i].p)), q = vec3f(prog.local(request.segments[i].q));
    std::copy(p.begin(), p.end(), plan.segment_p.begin() + 4 * i);
    std::copy(q.begin(), q.end(), plan.segment_q.begin() + 4 * i);
  }
  auto& u = plan.uniforms;
  u.push_back(ints("u_size", 2, {plan.width, plan.height}));
  u.push_back(floats(shader::kBackground, 4, {0, 0, 0, 0}));
  u.push_back(floats("u_forward", 3, {0, 0, -1}));
  u.push_back(floats("u_right", 3, {1, 0, 0}));
  u.push_back(floats("u_up", 3, {0, 1, 0}));
  u.push_back(floats("u_light_dir", 3, {0, 0, -1}));
  add_method_uniforms(request.method_options, u);
  return plan;
}

}  // namespace tpps

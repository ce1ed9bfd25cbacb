#include "renderer/render_plan.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "renderer/shader_codegen.h"

namespace tpps {

namespace {

UniformValue floats(std::string name, int components, std::vector<float> values) {
  UniformValue u;
  u.name = std::move(name);
  u.components = components;
  u.floats = std::move(values);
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

void add_solid_uniforms(const std::vector<Solid>& solids, std::vector<UniformValue>& out) {
  std::vector<float> points, colors;
  for (const Solid& s : solids) {
    for (const glm::dvec3& p : s.points) {
      auto f = vec3f(p);
      points.insert(points.end(), f.begin(), f.end());
    }
    auto c = vec3f(s.color);
    colors.insert(colors.end(), c.begin(), c.end());
  }
  out.push_back(floats("u_points", 3, std::move(points)));
  out.push_back(floats("u_colors", 3, std::move(colors)));
}

void add_method_uniforms(const MethodOptions& o, std::vector<UniformValue>& out) {
  out.push_back(floats("u_delta", 1, {static_cast<float>(o.delta)}));
  out.push_back(ints("u_max_iterations", 1, {o.max_iterations}));
}

void set_program(RenderPlan& plan, const std::vector<Solid>& solids, Method method) {
  plan.method = method;
  plan.fragment_source = assemble_fragment_program(solids, method);
  plan.vertex_source = vertex_program();
  plan.program_key = source_hash(plan.vertex_source + '\0' + plan.fragment_source);
}

}  // namespace

RenderPlan plan_render(const Scene& scene, unsigned outputs) {
  RenderPlan plan;
  set_program(plan, scene.solids, resolve_method(scene.method, scene.solids));
  plan.width = scene.image.width;
  plan.height = scene.image.height;
  plan.outputs = outputs;
  plan.flip_rows = true;
  const ResolvedCamera cam = resolve_camera(scene);
  auto& u = plan.uniforms;
  u.push_back(ints("u_mode", 1, {0}));
  u.push_back(ints("u_size", 2, {plan.width, plan.height}));
  u.push_back(floats("u_eye", 3, vec3f(cam.eye)));
  u.push_back(floats("u_forward", 3, vec3f(cam.forward)));
  u.push_back(floats("u_right", 3, vec3f(cam.right)));
  u.push_back(floats("u_up", 3, vec3f(cam.up)));
  u.push_back(floats("u_extent", 2, {static_cast<float>(cam.extent_x), static_cast<float>(cam.extent_y)}));
  u.push_back(floats("u_far", 1, {static_cast<float>(cam.far)}));
  u.push_back(ints("u_orthographic", 1, {cam.projection == Projection::Orthographic ? 1 : 0}));
  u.push_back(ints("u_want_normal", 1, {1}));
  const glm::dvec4& bg = scene.image.background;
  u.push_back(floats("u_background", 4, {float(bg.r), float(bg.g), float(bg.b), float(bg.a)}));
  // Default light: from the upper left, behind the eye.
  glm::dvec3 light = glm::normalize(
      scene.light.direction.value_or(cam.forward + 0.45 * cam.right - 0.6 * cam.up));
  u.push_back(floats("u_light_dir", 3, vec3f(light)));
  add_method_uniforms(scene.method_options, u);
  add_solid_uniforms(scene.solids, u);
  return plan;
}

RenderPlan plan_intersect(const IntersectRequest& request) {
  RenderPlan plan;
  const std::vector<Solid> solids{request.solid};
  set_program(plan, solids, resolve_method(request.method, solids));
  const int n = static_cast<int>(request.segments.size());
  plan.width = std::min(n, 1024);
  plan.height = (n + plan.width - 1) / plan.width;
  plan.flip_rows = false;
  plan.outputs = kOutDepth | kOutNormal | kOutEntry | kOutExit;
  plan.segment_p.assign(static_cast<std::size_t>(plan.width) * plan.height * 4, 0.0f);
  plan.segment_q = plan.segment_p;
  for (int i = 0; i < n; ++i) {
    auto p = vec3f(request.segments[i].p), q = vec3f(request.segments[i].q);
    std::copy(p.begin(), p.end(), plan.segment_p.begin() + 4 * i);
    std::copy(q.begin(), q.end(), plan.segment_q.begin() + 4 * i);
  }
  auto& u = plan.uniforms;
  u.push_back(ints("u_mode", 1, {1}));
  u.push_back(ints("u_size", 2, {plan.width, plan.height}));
  u.push_back(ints("u_want_normal", 1, {0}));
  u.push_back(floats("u_background", 4, {0, 0, 0, 0}));
  u.push_back(floats("u_forward", 3, {0, 0, -1}));
  u.push_back(floats("u_right", 3, {1, 0, 0}));
  u.push_back(floats("u_up", 3, {0, 1, 0}));
  u.push_back(floats("u_light_dir", 3, {0, 0, -1}));
  add_method_uniforms(request.method_options, u);
  add_solid_uniforms(solids, u);
  return plan;
}

}  // namespace tpps

#include "renderer/scene/methods.h"

#include "renderer/core/error.h"
#include "renderer/scene/scene.h"

namespace tpps {

const std::vector<MethodInfo>& methods() {
  static const std::vector<MethodInfo> table = {
      {Method::Auto, "auto", "", {}, true, "picks the best available method for the scene", false},
      {Method::NewtonFd, "newton-fd", "method_newton_fd.glsl", {}, true,
       "the paper's method: six face systems, Newton with a finite-difference Jacobian", false},
      {Method::Newton, "newton", "method_newton.glsl", {"solve_face.glsl", "solve_inside.glsl"}, true,
       "Newton with the analytic Jacobian and watertight face borders", false},
      {Method::Planes, "planes", "method_planes.glsl", {}, true,
       "closed-form clipping against face planes (convex faceted solids)", false},
      {Method::March, "march", "method_march.glsl", {"solve_face.glsl", "solve_inside.glsl"}, true,
       "robust marching with bisection (curvilinear, non-convex; all intervals)", false},
      {Method::Tessellate, "tessellate", "method_tessellate.glsl", {}, true,
       "baseline: faces cut into N x N quads (method_options.tessellation), rasterized with a depth test", true,
       MethodInfo::Runs::Gpu, "tessellate.vert.glsl", 6, 32},
      {Method::RasterNewton, "raster-newton", "method_raster_newton.glsl", {"solve_face.glsl"}, true,
       "a coarse tessellation grown by its chord error, rasterized; each fragment's point polished by Newton "
       "on its face (analytic Jacobian)", true,
       MethodInfo::Runs::Gpu, "raster_newton.vert.glsl", 42, 8},
      {Method::Exact, "exact", "", {}, true, "CPU oracle in exact rational arithmetic (CGAL; convex faceted solids)", false,
       MethodInfo::Runs::Cpu},
  };
  return table;
}

const MethodInfo& method_info(Method method) {
  for (const MethodInfo& m : methods())
    if (m.method == method) return m;
  throw InternalError("unknown method enum");
}

int tessellation_for(Method method, const MethodOptions& options) {
  return options.tessellation > 0 ? options.tessellation : method_info(method).default_tessellation;
}

long long rasterized_triangles(Method method, const MethodOptions& options, std::size_t solids) {
  const long long n = tessellation_for(method, options);
  return 2LL * method_info(method).vertices_per_quad * n * n * static_cast<long long>(solids);
}

std::string to_string(Method method) { return method_info(method).name; }

std::string available_method_names() {
  std::string out;
  for (const MethodInfo& m : methods())
    if (m.available) out += (out.empty() ? "" : ", ") + m.name;
  return out;
}

}  // namespace tpps

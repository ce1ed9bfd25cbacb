#include "renderer/plan/shader_codegen.h"

#include <algorithm>

#include "renderer/core/embedded.h"
#include "renderer/core/error.h"
#include "renderer/plan/raster_cull.h"
#include "renderer/core/hash.h"
#include "renderer/expr/tape.h"
#include "renderer/plan/shader_interface.h"

namespace tpps {

namespace {
std::string shader_file(std::string_view name) {
  std::string_view text = embedded::shaders(name);
  if (text.empty()) throw InternalError("shader file not embedded: " + std::string(name));
  return std::string(text);
}

std::string method_file(Method method) {
  const MethodInfo& info = method_info(method);
  if (info.shader_file.empty()) throw InternalError("method " + info.name + " has no shader");
  return info.shader_file;
}

const std::string kVars[3] = {"p.x", "p.y", "p.z"};

// Σ u_points[offset+k] · f_k, one term per line; `locals` receives the group's shared
// subexpressions (expr::to_glsl_group), one statement per line. Terms that are 0 are dropped.
std::string weighted_sum(const Solid& s, std::size_t offset, const std::vector<expr::NodePtr>& f,
                         const std::string& indent, const std::string& prefix, std::string& locals) {
  expr::Tape tape;  // folds constants without walking a shared DAG once per path
  std::vector<std::size_t> kept;
  std::vector<expr::NodePtr> roots;
  for (std::size_t k = 0; k < f.size(); ++k) {
    const int slot = tape.add(f[k]);
    if (tape.is_number(slot) && tape.number(slot) == 0.0) continue;
    kept.push_back(k);
    roots.push_back(f[k]);
  }
  const expr::GlslGroup group = expr::to_glsl_group(roots, kVars, prefix);
  for (const std::string& line : group.locals) locals += "  " + line + "\n";
  std::string out;
  for (std::size_t i = 0; i < kept.size(); ++i) {
    out += i == 0 ? "" : "\n" + indent + "+ ";
    out += "u_points[" + std::to_string(offset + kept[i]) + "] * " + group.expressions[i] + "  /* " +
           s.point_names[kept[i]] + " */";
  }
  return kept.empty() ? "vec3(0.0)" : out;
}

std::string dispatch(const std::string& signature, const std::string& call_prefix, const std::string& args,
                     std::size_t count, const std::string& fallback) {
  std::string out = signature + " {\n";
  if (count == 1) return out + "  return " + call_prefix + "0(" + args + ");\n}\n\n";
  out += "  switch (s) {\n";
  for (std::size_t i = 0; i < count; ++i)
    out += "    case " + std::to_string(i) + ": return " + call_prefix + std::to_string(i) + "(" + args + ");\n";
  return out + "  }\n  return " + fallback + ";\n}\n\n";
}
}  // namespace

std::string generate_solids_glsl(const std::vector<Solid>& solids, const ShaderFeatures& features,
                                 const gl::StopToken& stop) {
  std::size_t total_points = 0;
  for (const Solid& s : solids) total_points += s.points.size();
  const std::string ns = std::to_string(solids.size());
  std::string out;
  out += "// tpps program, generated part: from the scene's solids.\n";
  auto flag = [](bool b) { return std::string(b ? "true" : "false"); };
  out += "// Program variant (what this draw needs; not numbers, so camera and points stay uniforms).\n";
  out += "const bool SEGMENT_MODE = " + flag(features.segment_mode) + ";\n";
  out += "const bool ORTHOGRAPHIC = " + flag(features.orthographic) + ";\n";
  out += "const bool ENDS_MAY_BE_INSIDE = " + flag(features.ends_may_be_inside) + ";\n";
  out += "const int SAMPLES_PER_AXIS = " + std::to_string(features.samples_per_axis) + ";\n";
  out += "const bool WANT_NORMAL = " + flag(features.want_normal) + ";\n";
  out += "const bool WANT_PARAMS = " + flag(features.want_params) + ";\n";
  out += "const bool WRITE_DATA = " + flag(features.write_data) + ";\n";
  out += "const bool WRITE_INTERVALS = " + flag(features.write_intervals) + ";\n";
  out += "const bool COLOR_UNORM8 = " + flag(features.color_unorm8) + ";\n";
  out += "const bool COLOR_HALF = " + flag(features.color_half) + ";\n";
  out += "// Arithmetic type of the planes clip (method_options.precision).\n";
  out += features.fp64 ? "#define real double\n#define real3 dvec3\n#define real4 dvec4\n\n"
                       : "#define real float\n#define real3 vec3\n#define real4 vec4\n\n";
  out += "const int NUM_SOLIDS = " + ns + ";\n";
  out += "uniform vec3 u_points[" + std::to_string(total_points) + "];  // control points, solid by solid\n";
  out += "uniform vec3 u_colors[" + ns + "];\n";
  if (features.bounds) out += "uniform vec3 u_bounds_lo[" + ns + "];\nuniform vec3 u_bounds_hi[" + ns + "];\n";
  out += "\n";
  std::size_t offset = 0;
  for (std::size_t i = 0; i < solids.size(); ++i) {
    gl::throw_if_stopped(stop);
    const Solid& s = solids[i];
    const std::string id = std::to_string(i);
    out += "// solid " + id + (s.preset.empty() ? " (weights)" : " (preset " + s.preset + ")") + "\n";
    std::string locals;
    const std::string sum = weighted_sum(s, offset, s.weights, "       ", "t", locals);
    out += "vec3 solid_" + id + "(vec3 p) {\n" + locals + "  return " + sum + ";\n}\n\n";
    if (features.derivatives) {
      out += "// M and its partial derivatives dM/du, dM/dv, dM/dw (symbolic, from the weights).\n";
      out += "vec3 solid_eval_" + id + "(vec3 p, out mat3 dM) {\n";
      for (int var = 0; var < 3; ++var) {
        gl::throw_if_stopped(stop);
        std::vector<expr::NodePtr> d;
        for (const auto& f : s.weights) d.push_back(expr::derivative(f, var));
        std::string dlocals;
        const std::string dsum = weighted_sum(s, offset, d, "          ", "d" + std::to_string(var) + "_", dlocals);
        out += dlocals + "  dM[" + std::to_string(var) + "] = " + dsum + ";\n";
      }
      out += "  return solid_" + id + "(p);\n}\n\n";
    }
    offset += s.points.size();
  }
  out += "// M(u, v, w) of solid `s`.\n";
  out += dispatch("vec3 solid_point(int s, vec3 p)", "solid_", "p", solids.size(), "vec3(0.0)");
  if (features.derivatives)
    out += dispatch("vec3 solid_eval(int s, vec3 p, out mat3 dM)", "solid_eval_", "p, dM", solids.size(),
                    "vec3(0.0)");
  out += "vec3 solid_color(int s) { return u_colors[s]; }\n\n";
  if (features.bounds) {
    out += "// Where P→Q is inside solid s's bounding box (t range); false when it misses the box.\n";
    out += "bool solid_span(int s, vec3 P, vec3 Q, out vec2 span) {\n"
           "  vec3 D = Q - P;\n"
           "  vec3 inv = 1.0 / D;\n"
           "  vec3 a = (u_bounds_lo[s] - P) * inv, b = (u_bounds_hi[s] - P) * inv;\n"
           "  vec3 lo = min(a, b), hi = max(a, b);\n"
           "  span = vec2(max(max(lo.x, lo.y), max(lo.z, 0.0)), min(min(hi.x, hi.y), min(hi.z, 1.0)));\n"
           "  return span.x <= span.y;\n}\n\n";
  } else {
    out += "bool solid_span(int s, vec3 P, vec3 Q, out vec2 span) {\n  span = vec2(0.0, 1.0);\n  return true;\n}\n\n";
  }
  if (features.face_bounds) {
    out += "uniform vec3 u_face_lo[" + std::to_string(6 * solids.size()) + "];\n";
    out += "uniform vec3 u_face_hi[" + std::to_string(6 * solids.size()) + "];\n";
    out += "// False when P + t D misses the bounding box of parameter face `face` of solid `s`.\n";
    out += "bool face_may_hit(int s, int face, vec3 P, vec3 D) {\n"
           "  vec3 inv = 1.0 / D;\n"
           "  vec3 a = (u_face_lo[6 * s + face] - P) * inv, b = (u_face_hi[6 * s + face] - P) * inv;\n"
           "  vec3 lo = min(a, b), hi = max(a, b);\n"
           "  return max(max(lo.x, lo.y), max(lo.z, 0.0)) <= min(min(hi.x, hi.y), min(hi.z, 1.0));\n}\n\n";
  }
  if (features.curved_flags) {
    out += "// Solids with a curved face (more Newton seeds).\nconst bool SOLID_CURVED[" + ns + "] = bool[](";
    for (std::size_t i = 0; i < solids.size(); ++i)
      out += std::string(i ? ", " : "") + (features.curved[i] ? "true" : "false");
    out += ");\n";
    out += "// Newton seeds per face (solve_face.glsl face_seed): 1 on a convex faceted solid, 7 where a\n"
           "// face collapses (a pole, an axis), else 5.\nconst int SOLID_SEEDS[" + ns + "] = int[](";
    for (std::size_t i = 0; i < solids.size(); ++i) {
      const bool collapsed = i < features.collapsed.size() && features.collapsed[i];
      out += std::string(i ? ", " : "") + (!features.curved[i] ? "1" : collapsed ? "7" : "5");
    }
    out += ");\n\n";
  }
  if (!features.hull_solids.empty()) {
    // plan_groups gives the hulls a program of their own: a program is all hulls or none.
    if (!std::all_of(features.hull_solids.begin(), features.hull_solids.end(), [](bool b) { return b; }))
      throw InternalError("a raster-newton program mixes hull and polished solids");
    out += "// raster-newton: solids drawn as their hulls and traced by the closed form (planes).\n#define RASTER_HULLS\n\n";
  }
  if (features.planes) {
    std::size_t total = 0;
    std::string starts = "0";
    for (std::size_t count : features.plane_counts) starts += ", " + std::to_string(total += count);
    out += "// Outward face planes (n, d): inside when dot(n, x) <= d; per solid a range.\n";
    out += "uniform real4 u_planes[" + std::to_string(std::max<std::size_t>(total, 1)) + "];\n";
    out += "uniform int u_plane_face[" + std::to_string(std::max<std::size_t>(total, 1)) + "];\n";
    out += "const int PLANE_START[" + std::to_string(solids.size() + 1) + "] = int[](" + starts + ");\n\n";
  }
  return out;
}

namespace {
// The GLSL name of a method's renamed entry points: "newton" -> newton_intersect, ...
std::string entry_prefix(Method m) {
  std::string name = method_info(m).name;
  for (char& c : name)
    if (c == '-') c = '_';
  return name;
}

// Several ray methods in one program: their shared files once, each method file with its
// entry points renamed (the files are not edited: a macro renames them while it is included),
// SOLID_GROUPS for main.glsl's trace() (one loop per method over its solids) and
// method_normal dispatching on the solid's method (once per sample, after the nearest hit).
std::string per_solid_methods(const std::vector<Method>& solid_methods) {
  std::vector<Method> distinct;
  for (Method m : solid_methods) {
    if (method_info(m).rasterized || m == Method::NewtonFd || method_info(m).runs_on != MethodInfo::Runs::Gpu)
      throw InternalError("method " + to_string(m) + " cannot share a program with other methods");
    if (std::find(distinct.begin(), distinct.end(), m) == distinct.end()) distinct.push_back(m);
  }
  std::sort(distinct.begin(), distinct.end());
  std::vector<std::string> includes;
  for (Method m : distinct)
    for (const std::string& include : method_info(m).shader_includes)
      if (std::find(includes.begin(), includes.end(), include) == includes.end()) includes.push_back(include);
  std::string out;
  for (const std::string& include : includes) out += shader_file(include) + "\n";
  for (Method m : distinct) {
    const std::string prefix = entry_prefix(m);
    out += "#define method_intersect " + prefix + "_intersect\n#define method_normal " + prefix + "_normal\n";
    out += shader_file(method_file(m)) + "\n#undef method_intersect\n#undef method_normal\n\n";
  }
  out += "const int SOLID_METHOD[NUM_SOLIDS] = int[](";
  for (std::size_t i = 0; i < solid_methods.size(); ++i)
    out += (i ? ", " : "") + std::to_string(static_cast<int>(solid_methods[i]));
  out += ");\n";
  // main.glsl's trace(): one loop per method over that method's solids.
  std::string groups = "#define SOLID_GROUPS";
  for (Method m : distinct) {
    const std::string prefix = entry_prefix(m);
    std::string list;
    int count = 0;
    for (std::size_t i = 0; i < solid_methods.size(); ++i)
      if (solid_methods[i] == m) list += (count++ ? ", " : "") + std::to_string(i);
    out += "const int SOLIDS_" + prefix + "[" + std::to_string(count) + "] = int[](" + list + ");\n";
    groups += " for (int k = 0; k < " + std::to_string(count) + "; ++k) TRACE_SOLID(SOLIDS_" + prefix + "[k], " +
              prefix + "_intersect)";
  }
  out += groups + "\n\n";
  std::string normal = "vec3 method_normal(int solid, vec3 P, vec3 Q, Hit h, vec3 basis_i, vec3 basis_j, vec3 basis_k) {\n";
  for (std::size_t k = 0; k < distinct.size(); ++k) {
    const std::string prefix = entry_prefix(distinct[k]);
    const std::string test = k + 1 < distinct.size()
                                 ? "  if (SOLID_METHOD[solid] == " + std::to_string(static_cast<int>(distinct[k])) + ") "
                                 : "  ";
    normal += test + "return " + prefix + "_normal(solid, P, Q, h, basis_i, basis_j, basis_k);\n";
  }
  return out + normal + "}\n\n";
}
}  // namespace

std::string assemble_fragment_program(const std::vector<Solid>& solids, Method method,
                                      const ShaderFeatures& features, const gl::StopToken& stop) {
  // The output interface goes right after prelude.glsl's `#version` line (its outputs use it).
  const std::string prelude = shader_file("prelude.glsl");
  const std::size_t version_end = prelude.find('\n') + 1;
  std::string program = prelude.substr(0, version_end) + shader::glsl_interface() + prelude.substr(version_end) +
                        "\n" + generate_solids_glsl(solids, features, stop) +
                        shader_file("face_param.glsl") + "\n" + shader_file("pixel_ray.glsl") + "\n" +
                        shader_file("color_output.glsl") + "\n";
  if (features.solid_methods.empty() || method_info(method).rasterized) {
    for (const std::string& include : method_info(method).shader_includes) program += shader_file(include) + "\n";
    if (!features.hull_solids.empty())  // the closed form for the hull solids, renamed
      program += "#define method_intersect planes_intersect\n#define method_normal planes_normal\n" +
                 shader_file(method_file(Method::Planes)) + "\n#undef method_intersect\n#undef method_normal\n\n";
    // raster-newton's exit-pass searches, only where the draw has an exit pass (never for
    // hulls, drawn in the entry pass alone): an image's program holds none of their text.
    if (method == Method::RasterNewton && features.exit_pass && features.hull_solids.empty())
      program += "#define RASTER_EXIT_PASS\n" + shader_file("solve_inside.glsl") + "\n" +
                 shader_file("raster_newton_exit.glsl") + "\n";
    program += shader_file(method_file(method)) + "\n";
  } else {
    program += per_solid_methods(features.solid_methods);
  }
  return method_info(method).rasterized ? program : program + shader_file("main.glsl");
}

std::string vertex_program(const std::vector<Solid>& solids, Method method, const ShaderFeatures& features,
                           const gl::StopToken& stop) {
  if (!method_info(method).rasterized) return shader_file("footprint.vert.glsl");
  // raster-newton's culling masks: cells per face side (renderer/plan/raster_cull.h).
  const std::string cull_cells =
      method == Method::RasterNewton ? "const int kCullCells = " + std::to_string(kCullCells) + ";\n" : "";
  return "#version 450 core\n" + generate_solids_glsl(solids, features, stop) + cull_cells +
         shader_file("face_param.glsl") + "\n" + shader_file("raster_clip.glsl") + "\n" +
         shader_file(method_info(method).vertex_file);
}

std::uint64_t source_hash(const std::string& source) { return fnv1a64(source); }

}  // namespace tpps

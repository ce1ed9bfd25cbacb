#include "renderer/shader_codegen.h"

#include "renderer/embedded.h"
#include "renderer/error.h"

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
}  // namespace

std::string generate_solids_glsl(const std::vector<Solid>& solids) {
  static const std::string vars[3] = {"p.x", "p.y", "p.z"};
  std::size_t total_points = 0;
  for (const Solid& s : solids) total_points += s.points.size();
  std::string out;
  out += "// tpps fragment program, part 2 of 4: generated from the scene's solids.\n";
  out += "const int NUM_SOLIDS = " + std::to_string(solids.size()) + ";\n";
  out += "uniform vec3 u_points[" + std::to_string(total_points) + "];  // control points, solid by solid\n";
  out += "uniform vec3 u_colors[" + std::to_string(solids.size()) + "];\n\n";
  std::size_t offset = 0;
  for (std::size_t i = 0; i < solids.size(); ++i) {
    const Solid& s = solids[i];
    out += "// solid " + std::to_string(i) + (s.preset.empty() ? " (weights)" : " (preset " + s.preset + ")") + "\n";
    out += "vec3 solid_" + std::to_string(i) + "(vec3 p) {\n  return ";
    for (std::size_t k = 0; k < s.points.size(); ++k) {
      if (k) out += "\n       + ";
      out += "u_points[" + std::to_string(offset + k) + "] * " + expr::to_glsl(*s.weights[k], vars) +
             "  /* " + s.point_names[k] + " */";
    }
    out += ";\n}\n\n";
    offset += s.points.size();
  }
  out += "// M(u, v, w) of solid `s`.\nvec3 solid_point(int s, vec3 p) {\n";
  if (solids.size() == 1) {
    out += "  return solid_0(p);\n}\n\n";
  } else {
    out += "  switch (s) {\n";
    for (std::size_t i = 0; i < solids.size(); ++i)
      out += "    case " + std::to_string(i) + ": return solid_" + std::to_string(i) + "(p);\n";
    out += "  }\n  return vec3(0.0);\n}\n\n";
  }
  out += "vec3 solid_color(int s) { return u_colors[s]; }\n";
  out += "bool solid_may_hit(int s, vec3 P, vec3 Q) { return true; }\n\n";
  return out;
}

std::string assemble_fragment_program(const std::vector<Solid>& solids, Method method) {
  return shader_file("prelude.glsl") + "\n" + generate_solids_glsl(solids) + shader_file(method_file(method)) +
         "\n" + shader_file("main.glsl");
}

std::string vertex_program() { return shader_file("fullscreen.vert.glsl"); }

std::uint64_t source_hash(const std::string& source) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : source) h = (h ^ c) * 1099511628211ull;
  return h;
}

}  // namespace tpps

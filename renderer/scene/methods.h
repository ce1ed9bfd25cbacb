#pragma once
// The intersection methods: names, where each runs (one GLSL file, or the CPU oracle) and
// whether it is available in this build. The single table every parser and doc reads.
#include <string>
#include <string_view>
#include <vector>

namespace tpps {

enum class Method { Auto, NewtonFd, Newton, Planes, March, Exact, Tessellate, RasterNewton };

struct MethodInfo {
  Method method;
  std::string name;         // as in JSON: "newton-fd"
  std::string shader_file;  // shaders/<file> for GPU methods; empty for CPU methods
  std::vector<std::string> shader_includes;  // shared shaders/ files placed before it
  bool available;           // false: named in the schema, not built yet
  std::string summary;      // one line for --help and errors
  /// Rasterizes tessellated faces (its shader_file is a whole fragment stage with its own
  /// main, drawn over shaders/tessellate.vert.glsl) instead of tracing one segment per
  /// fragment: camera images only, no intersect.
  bool rasterized = false;
  /// Where the method runs: a GLSL program on the render device, or a CPU method registered
  /// by its library (renderer/api/cpu_methods.h; `exact` by the oracle). The frame producer
  /// (renderer/api/frame_producer.h) is the one place that reads it.
  enum class Runs { Gpu, Cpu };
  Runs runs_on = Runs::Gpu;
  /// Rasterized methods: the vertex stage (shaders/<file>) that makes the triangles, the
  /// vertices it draws per quad of the N x N grid of each face, and N when
  /// method_options.tessellation is not given.
  std::string vertex_file = "";
  int vertices_per_quad = 0;
  int default_tessellation = 0;
};

/// Every method, in documentation order.
const std::vector<MethodInfo>& methods();
const MethodInfo& method_info(Method method);
std::string to_string(Method method);

/// "newton-fd, exact, ..." — the available names, for messages.
std::string available_method_names();

}  // namespace tpps

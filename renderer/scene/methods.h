#pragma once
// The intersection methods: names, where each runs (one GLSL file, or the CPU oracle) and
// whether it is available in this build. The single table every parser and doc reads.
#include <string>
#include <string_view>
#include <vector>

#include "renderer/core/stop_token.h"

namespace tpps {

enum class Method { Auto, NewtonFd, Newton, Planes, March, Exact, Tessellate };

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
};

/// Every method, in documentation order.
const std::vector<MethodInfo>& methods();
const MethodInfo& method_info(Method method);
std::string to_string(Method method);

/// The method that runs for `requested` on these solids (auto picks; others are themselves).
/// auto samples the solids' faces and polls `stop` (throws gl::DrawCancelled).
struct Solid;
Method resolve_method(Method requested, const std::vector<Solid>& solids, const gl::StopToken& stop = {});

/// The same for `tpps intersect` / POST /v1/intersect, where every interval counts: auto picks
/// `planes` for a certified convex faceted solid and `march` (all intervals) otherwise —
/// `newton`'s convex semantics would join the two chords of a non-convex solid into one.
Method resolve_intersect_method(Method requested, const Solid& solid, const gl::StopToken& stop = {});

/// "newton-fd, exact, ..." — the available names, for messages.
std::string available_method_names();

}  // namespace tpps

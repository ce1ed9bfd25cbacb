// Registers `exact` with the frame producer (renderer/api/cpu_methods.h) when the oracle is
// linked into a program.
#include "renderer/api/cpu_methods.h"
#include "renderer/oracle/exact.h"

namespace tpps {
namespace {

[[maybe_unused]] const bool registered = [] {
  register_cpu_method({Method::Exact,
                       [](const ResolvedScene& scene, unsigned outputs, const gl::StopToken& stop) {
                         return exact_render(scene, outputs, stop);
                       },
                       [](const ResolvedIntersect& r, const gl::StopToken&) {
                         return exact_intersect(r.request.solid, r.request.segments);
                       }});
  return true;
}();

}  // namespace
}  // namespace tpps

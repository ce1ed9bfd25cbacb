// TEMPORARY placeholder until the CGAL oracle lands (issue 4); deleted by that change.
#include "renderer/cpu_methods.h"
#include "renderer/error.h"

namespace tpps {
void check_exact_applicable(const Solid&, const std::string& path) {
  throw UserError(path, "method exact is not available in this build", "not_renderable");
}
std::vector<SegmentHit> exact_intersect(const Solid& s, const std::vector<Segment>&) {
  check_exact_applicable(s, "solid");
  return {};
}
Frame exact_render(const Scene& s, unsigned, const gl::StopToken&) {
  check_exact_applicable(s.solids.at(0), "solids[0]");
  return {};
}
}  // namespace tpps

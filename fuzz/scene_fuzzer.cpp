// libFuzzer target: request JSON text -> parse_json_text -> parse_scene / parse_intersect_request.
// A tpps::UserError is the expected answer to bad input; any other exception escaping, a
// crash, or a sanitizer report is a finding. Small parsed scenes also go through the CPU-only
// analysis the resolve stage runs first (solid_facts: sampled_bounds, analyze_faces, all_face_bounds); on big
// inputs that analysis is slow by design (~10^4 evaluations of every weight, see RESULTS.md,
// finding 2) and would only make the fuzzer report timeouts, so it is limited to small inputs.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "renderer/core/error.h"
#include "renderer/scene/methods.h"
#include "renderer/scene/scene_json.h"
#include "renderer/geometry/solid_facts.h"

namespace {

constexpr std::size_t kMaxAnalyzedBytes = 1024;

void analyze(const std::vector<tpps::Solid>& solids) {
  for (const tpps::Solid& s : solids) (void)tpps::solid_facts(s, true);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  nlohmann::json request;
  try {
    request = tpps::parse_json_text(text);
  } catch (const tpps::UserError&) {
    return 0;
  }
  try {
    tpps::Scene scene = tpps::parse_scene(request);
    if (size <= kMaxAnalyzedBytes) analyze(scene.solids);
  } catch (const tpps::UserError&) {
  }
  try {
    tpps::IntersectRequest r = tpps::parse_intersect_request(request);
    if (size <= kMaxAnalyzedBytes) analyze({r.solid});
  } catch (const tpps::UserError&) {
  }
  return 0;
}

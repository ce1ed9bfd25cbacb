#include "renderer/geometry/solid_facts.h"

#include "renderer/geometry/certified_facts.h"
#include "renderer/geometry/solid_memo.h"

namespace tpps {

namespace detail {
std::string solid_key(const Solid& solid) {
  std::string key(reinterpret_cast<const char*>(solid.points.data()), solid.points.size() * sizeof(glm::dvec3));
  for (const expr::NodePtr& f : solid.weights) key += '\0' + expr::to_string(*f);
  return key;
}
}  // namespace detail

SolidFacts solid_facts(const Solid& solid, bool with_face_bounds, const gl::StopToken& stop) {
  static detail::SolidMemo<SolidFacts> memo;
  std::string key = detail::solid_key(solid);
  std::optional<SolidFacts> facts = memo.find(key);
  if (facts && (facts->face_bounds || !with_face_bounds)) return *facts;
  if (!facts) {
    facts.emplace();
    facts->bounds = certified_bounds(solid, SolidEnclosure(solid), sampled_bounds(solid, stop), stop);
    facts->faces = analyze_faces(solid, facts->bounds, stop);
  }
  if (with_face_bounds)
    facts->face_bounds = certified_face_bounds(solid, SolidEnclosure(solid), all_face_bounds(solid, facts->bounds, stop), stop);
  // Another thread may have stored the face boxes meanwhile: keep them.
  if (!facts->face_bounds)
    if (std::optional<SolidFacts> now = memo.find(key); now && now->face_bounds) facts->face_bounds = now->face_bounds;
  memo.put(std::move(key), *facts);
  return *facts;
}

SamplingCounts sampling_counts() {
  return {sampling_count(SamplingKind::Bounds), sampling_count(SamplingKind::Faces),
          sampling_count(SamplingKind::FaceBounds)};
}

}  // namespace tpps

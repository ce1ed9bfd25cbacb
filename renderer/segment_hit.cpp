#include "renderer/segment_hit.h"

namespace tpps {

SegmentHit hit_from_frame(const Frame& f, std::size_t i) {
  SegmentHit h;
  if (!f.normal.empty()) {
    h.iterations = static_cast<int>(f.normal[4 * i + 3]);
    h.normal = {f.normal[4 * i], f.normal[4 * i + 1], f.normal[4 * i + 2]};
  }
  h.face_in = f.entry.empty() ? -1 : static_cast<int>(f.entry[4 * i + 3]);
  h.hit = !f.depth.empty() && f.depth[4 * i + 3] >= 0.0f;
  if (!h.hit) return h;
  h.t_in = f.depth[4 * i + 1];
  h.t_out = f.depth[4 * i + 2];
  h.solid = static_cast<int>(f.depth[4 * i + 3]);
  h.intervals = {{h.t_in, h.t_out}};
  if (!f.entry.empty()) h.uvw_in = {f.entry[4 * i], f.entry[4 * i + 1], f.entry[4 * i + 2]};
  if (!f.exit.empty()) {
    h.face_out = static_cast<int>(f.exit[4 * i + 3]);
    h.uvw_out = {f.exit[4 * i], f.exit[4 * i + 1], f.exit[4 * i + 2]};
  }
  return h;
}

}  // namespace tpps

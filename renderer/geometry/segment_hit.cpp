#include "renderer/geometry/segment_hit.h"

#include <algorithm>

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
  if (!f.more.empty()) {  // multi-interval methods: out1, in2, out2, in3, out3, in4, out4, count
    const float* m = &f.more[8 * i];
    const int count = static_cast<int>(m[7]);
    if (count > 1) {
      h.intervals = {{h.t_in, m[0]}};
      for (int k = 1; k < std::min(count, 4); ++k) h.intervals.push_back({m[2 * k - 1], m[2 * k]});
    }
  }
  if (!f.entry.empty()) h.uvw_in = {f.entry[4 * i], f.entry[4 * i + 1], f.entry[4 * i + 2]};
  if (!f.exit.empty()) {
    h.face_out = static_cast<int>(f.exit[4 * i + 3]);
    h.uvw_out = {f.exit[4 * i], f.exit[4 * i + 1], f.exit[4 * i + 2]};
  }
  return h;
}

}  // namespace tpps

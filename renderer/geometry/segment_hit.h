#pragma once
// SegmentHit: one segment's answer from any method, GPU or CPU, in one shape — what
// `intersect` prints and what the accuracy harness compares.
#include <utility>
#include <vector>

#include <glm/vec3.hpp>

#include "renderer/image/frame.h"

namespace tpps {

struct SegmentHit {
  bool hit = false;
  double t_in = 0.0, t_out = 0.0;                    // valid when hit (t_in == t_out: touching)
  std::vector<std::pair<double, double>> intervals;  // inside-intervals along t, sorted
  int face_in = -1, face_out = -1;                   // 0..5 = u=0, u=1, v=0, v=1, w=0, w=1
  glm::dvec3 uvw_in{0.0}, uvw_out{0.0};
  glm::dvec3 normal{0.0};                            // world normal at entry (if computed)
  int solid = -1;                                    // which solid (multi-solid scenes)
  int iterations = 0;                                // solver steps (0 for closed forms)
};

/// Reads segment i of an intersect-mode (or render) frame: depth, entry, exit, normal.
SegmentHit hit_from_frame(const Frame& frame, std::size_t index);

}  // namespace tpps

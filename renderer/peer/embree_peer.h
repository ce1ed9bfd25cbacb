#pragma once
// The Embree peer: an independent ray caster for the accuracy tests. It traces a segment
// P→Q (t ∈ [0,1], api.md) against the peer's triangles (peer_mesh.h) and returns every
// inside-interval:
// - the segment's line is clipped to the mesh's bounding box in double and Embree
//   (float32, robust mode, scene recentred and scaled to unit size) casts one ray from the
//   box entry, collecting every crossing through an intersect filter;
// - each crossing's t is recomputed in double: the plane of the (double) triangle for hull
//   meshes, a Newton/LM polish of M(face; x, y) = P + t·(Q − P) from the triangle's
//   parameters for tessellations (kept only when it converges near the mesh crossing);
// - entries and exits come from the triangle's orientation (outward): runs of one kind at
//   the same t (a crossing through a shared edge) count once — the same t within rounding
//   when both are on the true face, within the tessellation's error when either is a mesh t
//   (a polish that failed), so a chord shorter than that error between two polished crossings
//   (across a curved corner) is a chord, not a touch — and the ray starts outside the box, so
//   a segment that starts inside gets t_in = 0 by parity, not by a guess.
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "renderer/peer/peer_mesh.h"
#include "renderer/scene/scene.h"

namespace tpps::peer {

/// The peer's answer for one segment.
struct PeerAnswer {
  std::vector<std::pair<double, double>> intervals;  // inside-intervals within [0,1], sorted
  int crossings = 0;   // crossings found on the traced part of the line
  int defects = 0;     // two entries (or exits) in a row: a parity defect of the mesh
  int unpolished = 0;  // tessellation crossings whose polish failed (mesh t kept)
};

class EmbreePeer {
 public:
  /// Builds the mesh and the BVH (timed separately: mesh_seconds, bvh_seconds).
  explicit EmbreePeer(const Solid& solid, double relative_tolerance = 1e-5);
  ~EmbreePeer();
  EmbreePeer(const EmbreePeer&) = delete;
  EmbreePeer& operator=(const EmbreePeer&) = delete;

  /// Every inside-interval of `segment` (thread-safe).
  PeerAnswer trace(const Segment& segment) const;
  /// Embree alone: the first hit (rtcIntersect1, no filter, no refinement) along the segment,
  /// its t on P→Q; none on a miss. For measuring Embree's raw speed (and the accuracy of its
  /// float32 mesh hit) on the same rays.
  std::optional<double> first_hit(const Segment& segment) const;

  const PeerMesh& mesh() const { return mesh_; }
  double mesh_seconds() const { return mesh_seconds_; }
  double bvh_seconds() const { return bvh_seconds_; }

 private:
  struct Impl;
  PeerMesh mesh_;
  std::unique_ptr<Impl> impl_;
  double mesh_seconds_ = 0.0, bvh_seconds_ = 0.0;
};

}  // namespace tpps::peer

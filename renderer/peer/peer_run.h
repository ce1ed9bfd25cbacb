#pragma once
// One random scene through every GPU method and the Embree peer: the pixel rays of its
// camera and its random segments, each judged by peer_judge.h. Shared by the property test
// (tests/peer) and the bench (bench/peer_bench.cpp).
#include <map>
#include <string>
#include <vector>

#include "renderer/scene/methods.h"
#include "renderer/peer/peer_judge.h"
#include "renderer/peer/peer_scenes.h"
#include "renderer/gl/render_device.h"

namespace tpps::peer {

/// Counts for one method (over rays: pixel rays and segments).
struct MethodTally {
  long rays = 0, agree = 0, ambiguous = 0, wrong = 0;
  long holes = 0, spurious = 0, depth = 0, non_finite = 0;  // wrong, by cause
  long refused_scenes = 0;   // the method answered not_renderable
  double gpu_seconds = 0.0;  // wall time of the method's traces (program compiles included)
  double max_error_over_tau = 0.0;  // over agreeing rays that both hit
  void add(const MethodTally& o);
};

/// The peer's own numbers.
struct PeerStats {
  long scenes = 0, rays = 0, triangles = 0, crossings = 0, defects = 0, unpolished = 0;
  double mesh_seconds = 0.0, bvh_seconds = 0.0;
  double trace_seconds = 0.0;      // trace(): all crossings, refined in double (one thread)
  double first_hit_seconds = 0.0;  // rtcIntersect1 first hit only, the same rays (one thread)
  void add(const PeerStats& o);
};

/// A wrong answer, with what reproduces it.
struct WrongCase {
  std::string family, method, solid;  // solid: JSON text
  bool pixel = false;                 // a pixel ray (else a random segment)
  Segment segment;
  PeerComparison comparison;
  Summary reference;  // a second opinion: the exact oracle (faceted) or the curvilinear reference
};

struct SceneResult {
  std::map<Method, MethodTally> methods;
  PeerStats peer;
  std::vector<WrongCase> wrong;  // at most `keep_wrong` per method
};

/// The GPU methods compared: newton, newton-fd, march, raster-newton (pixel rays only: it
/// renders images), auto, and planes when `faceted`.
std::vector<Method> peer_methods(bool faceted);

/// Runs `scene` through `methods` and the peer.
SceneResult run_peer_scene(RenderDevice& device, const PeerScene& scene, const std::vector<Method>& methods,
                           int keep_wrong = 8, double relative_tolerance = 1e-5);

/// One line describing a wrong case (P, Q, method, family, both answers, solid).
std::string describe(const WrongCase& w);

}  // namespace tpps::peer

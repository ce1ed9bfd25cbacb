#pragma once
// Seeded random scenes for the peer comparison: one solid from a family (presets with
// random points, weight-defined curved, collapsed-pole, non-convex, thin, far from the
// origin, tiny, huge, segments grazing a vertex by 1-4 float32 ulps), a random camera (api.md pixel rays) and random segments with
// endpoints inside and outside. Every point is a float32 value, so the GPU and the peer see
// the same solid.
#include <random>
#include <string>
#include <vector>

#include "renderer/scene/scene.h"

namespace tpps::peer {

struct PeerScene {
  std::string family;
  std::string description;  // the scene as a render request (JSON text), for reproducing a case
  Scene scene;              // one solid, a camera, image W×H
  std::vector<Segment> segments;  // float32-rounded
  bool faceted = false;     // convex faceted (the exact hull; planes applies)
};

/// The family names, in a stable order.
const std::vector<std::string>& peer_families();

/// A random scene of `family` (its solid, camera and `segments` random segments), drawn
/// from `rng`; images are `image` × `image` pixels.
PeerScene random_peer_scene(const std::string& family, std::mt19937_64& rng, int image, int segments);

}  // namespace tpps::peer

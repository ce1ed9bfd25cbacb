#pragma once
// The two things a caller does with tpps, shared by the CLI and the HTTP service:
// render a scene to image bytes, and intersect segments with a solid.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "renderer/render_device.h"
#include "renderer/scene.h"
#include "renderer/segment_hit.h"

namespace tpps {

/// An encoded image and where the time went.
struct RenderOutput {
  std::vector<unsigned char> bytes;
  std::string content_type;  // image/png or image/x-exr
  DrawStats stats;
  double plan_ms = 0.0, encode_ms = 0.0, total_ms = 0.0;
  Method method = Method::NewtonFd;  // the method that ran (auto resolved)
};

/// Plans, draws on `device` and encodes `scene` in its image.format.
RenderOutput render_scene(RenderDevice& device, const Scene& scene, const gl::StopToken& stop = {});

/// Each segment's answer from the request's method (GPU: one fragment per segment, the
/// same program as render; CPU methods directly). `renderer` receives GL_RENDERER or "cpu".
std::vector<SegmentHit> intersect_hits(RenderDevice& device, const IntersectRequest& request,
                                       const gl::StopToken& stop = {}, std::string* renderer = nullptr);

/// One result object of the intersect answer.
nlohmann::json hit_json(const SegmentHit& hit);

/// Traces every segment through the same GLSL program as render and answers in the
/// documented JSON form (api.md "intersect").
nlohmann::json intersect_segments(RenderDevice& device, const IntersectRequest& request,
                                  const gl::StopToken& stop = {});

/// "u=0", "u=1", ..., "w=1" for face 0..5.
std::string face_name(int face);

/// The --stats object: compile/render/readback/encode/total ms and the renderer.
nlohmann::json stats_json(const RenderOutput& output);

}  // namespace tpps

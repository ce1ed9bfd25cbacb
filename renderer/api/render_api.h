#pragma once
// The two things a caller does with tpps, shared by the CLI and the HTTP service:
// render a scene to image bytes, and intersect segments with a solid.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "renderer/gl/render_device.h"
#include "renderer/scene/scene.h"
#include "renderer/geometry/segment_hit.h"

namespace tpps {

/// An encoded image and where the time went.
struct RenderOutput {
  std::vector<unsigned char> bytes;
  std::string content_type;  // image/png or image/x-exr
  DrawStats stats;
  double plan_ms = 0.0, encode_ms = 0.0, total_ms = 0.0;
  Method method = Method::NewtonFd;  // the method that ran (auto resolved)
};

/// RenderPlan::outputs for an image answer: PNG the 8-bit colour target; EXR the targets its
/// `image.channels` come from (colour as half floats, Z alone, N + iterations, u v w + face).
unsigned image_outputs(const ImageOptions& image);

/// A render ready for the device, built on the caller's thread: the plan (GPU methods) or
/// the scene (CPU methods).
struct PreparedRender {
  Method method = Method::NewtonFd;
  std::optional<RenderPlan> plan;  // GPU methods
  std::optional<Scene> cpu_scene;  // CPU methods (they plan nothing)
  double plan_ms = 0.0;
};

/// Resolves the method and plans `scene` (program source, uniforms, footprint). `stop` is
/// checked before planning (and is there for checks inside it): gl::DrawCancelled.
PreparedRender prepare_render(const Scene& scene, const gl::StopToken& stop = {});

/// A drawn frame, not yet encoded.
struct RenderedFrame {
  Frame frame;
  DrawStats stats;
  Method method = Method::NewtonFd;
  double plan_ms = 0.0;
};

/// What runs in the render queue: draws and reads back on `device` (or runs the CPU method)
/// and nothing else.
RenderedFrame draw_prepared(RenderDevice& device, PreparedRender prepared, const gl::StopToken& stop = {});

/// Encodes a drawn frame as `image` says (format, channels, compression): the caller's thread.
RenderOutput encode_rendered(RenderedFrame&& drawn, const ImageOptions& image);

/// prepare_render, draw_prepared and encode_rendered in one call (CLI, tests).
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

/// The --stats object: total_ms and its parts (plan, compile, render, readback, encode and
/// other: thread hand-offs, uniform upload), the method and the renderer.
nlohmann::json stats_json(const RenderOutput& output);

}  // namespace tpps

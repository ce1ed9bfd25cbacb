#pragma once
// The two things a caller does with tpps, shared by the CLI and the HTTP service:
// render a scene to image bytes, and intersect segments with a solid.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "renderer/api/frame_producer.h"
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
  std::vector<Method> solid_methods;  // per solid, what ran for it
};

/// RenderPlan::outputs for an image answer: PNG the 8-bit colour target; EXR the targets its
/// `image.channels` come from (colour as half floats, Z alone, N + iterations, u v w + face).
unsigned image_outputs(const ImageOptions& image);

/// Resolves `scene` (resolve_scene) and prepares its frame for the image it asks for
/// (image_outputs), on the caller's thread; draw_frame (frame_producer.h) draws it. `stop`
/// is polled while resolving and planning (gl::DrawCancelled).
PreparedFrame prepare_render(const Scene& scene, const gl::StopToken& stop = {});

/// Encodes a drawn frame as `image` says (format, channels, compression): the caller's thread.
RenderOutput encode_rendered(RenderedFrame&& drawn, const ImageOptions& image);

/// draw_frame and encode_rendered for a frame prepared beforehand (the CLI prepares it while
/// the GL context comes up); total_ms counts the plan's plan_ms and what follows it here.
RenderOutput render_prepared(RenderDevice& device, PreparedFrame prepared, const ImageOptions& image,
                             const gl::StopToken& stop = {});

/// prepare_render and render_prepared in one call (tests, tools).
RenderOutput render_scene(RenderDevice& device, const Scene& scene, const gl::StopToken& stop = {});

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

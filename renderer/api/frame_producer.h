#pragma once
// The frame producer: the one place that turns a resolved scene and the outputs a caller
// wants into a frame, on the render device (GPU methods) or on the CPU (registered CPU
// methods), and a resolved intersect into answers. `tpps render`, `tpps batch`, the server,
// `tpps accuracy` and the bench all come through here; nothing else asks where a method runs.
#include <future>
#include <optional>
#include <string>
#include <vector>

#include "renderer/core/stop_token.h"
#include "renderer/geometry/segment_hit.h"
#include "renderer/gl/render_device.h"
#include "renderer/image/frame.h"
#include "renderer/plan/render_plan.h"
#include "renderer/resolve/resolved_scene.h"

namespace tpps {

/// A frame ready for the device, built on the caller's thread: the scene and, for a GPU
/// method, its plan (program source, uniforms, footprint).
struct PreparedFrame {
  ResolvedScene scene;
  unsigned outputs = 0;            // RenderPlan::outputs
  std::optional<RenderPlan> plan;  // GPU methods
  double plan_ms = 0.0;            // resolve + plan
};

/// Plans `scene` for `outputs` when its method runs on the GPU (CPU methods plan nothing).
/// Polls `stop` (gl::DrawCancelled).
PreparedFrame prepare_frame(ResolvedScene scene, unsigned outputs, const gl::StopToken& stop = {});

/// A drawn frame, not yet encoded.
struct RenderedFrame {
  Frame frame;
  DrawStats stats;
  Method method = Method::NewtonFd;
  std::vector<Method> solid_methods;  // per solid, what ran
  double plan_ms = 0.0;
};

/// What runs in the render queue: draws and reads back on `device` (or runs the CPU method)
/// and nothing else. CPU methods fill float groups: kOutColor8/kOutColorHalf come back as
/// kOutColor and kOutZ as kOutDepth (the encoders take either).
RenderedFrame draw_frame(RenderDevice& device, PreparedFrame prepared, const gl::StopToken& stop = {});

/// draw_frame without waiting for it: a GPU method's draw is queued on the device and the
/// future waits for it (the caller encodes the previous frame meanwhile: `tpps batch`); a CPU
/// method runs now, on this thread, and throws here as draw_frame does.
std::future<RenderedFrame> submit_frame(RenderDevice& device, PreparedFrame prepared, const gl::StopToken& stop = {});

/// prepare_frame and draw_frame in one call (accuracy tools, tests).
RenderedFrame render_frame(RenderDevice& device, ResolvedScene scene, unsigned outputs,
                           const gl::StopToken& stop = {});

/// Each segment's answer from the resolved method (GPU: one fragment per segment, the same
/// program as render; CPU methods directly). `renderer` receives GL_RENDERER or "cpu".
std::vector<SegmentHit> intersect_hits(RenderDevice& device, const ResolvedIntersect& request,
                                       const gl::StopToken& stop = {}, std::string* renderer = nullptr);

}  // namespace tpps

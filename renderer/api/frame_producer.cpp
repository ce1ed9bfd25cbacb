#include "renderer/api/frame_producer.h"

#include <chrono>
#include <memory>

#include "renderer/api/cpu_methods.h"
#include "renderer/core/error.h"

namespace tpps {

namespace {
using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// The CPU methods fill float groups only: the same channels at full width.
unsigned cpu_outputs(unsigned outputs) {
  unsigned out = outputs & kOutAll;
  if (outputs & (kOutColor8 | kOutColorHalf)) out |= kOutColor;
  if (outputs & kOutZ) out |= kOutDepth;
  return out;
}
}  // namespace

PreparedFrame prepare_frame(ResolvedScene scene, unsigned outputs, const gl::StopToken& stop) {
  const auto start = Clock::now();
  gl::throw_if_stopped(stop);
  PreparedFrame p;
  p.outputs = outputs;
  if (!runs_on_cpu(scene.method)) p.plan = plan_render(scene, outputs, stop);
  p.scene = std::move(scene);
  p.plan_ms = ms_since(start);
  return p;
}

RenderedFrame draw_frame(RenderDevice& device, PreparedFrame prepared, const gl::StopToken& stop) {
  RenderedFrame out;
  out.method = prepared.scene.method;
  out.solid_methods = prepared.scene.solid_methods;
  out.plan_ms = prepared.plan_ms;
  if (!prepared.plan) {
    const auto cpu_start = Clock::now();
    out.frame = cpu_method(prepared.scene.method).render(prepared.scene, cpu_outputs(prepared.outputs), stop);
    out.stats.render_ms = ms_since(cpu_start);
    out.stats.renderer = "cpu";
    out.stats.backend = "cpu";
  } else {
    DrawResult drawn = device.draw(std::move(*prepared.plan), stop);
    out.stats = std::move(drawn.stats);
    out.frame = std::move(drawn.frame);
  }
  return out;
}

std::future<RenderedFrame> submit_frame(RenderDevice& device, PreparedFrame prepared, const gl::StopToken& stop) {
  if (!prepared.plan) {
    std::promise<RenderedFrame> done;
    done.set_value(draw_frame(device, std::move(prepared), stop));
    return done.get_future();
  }
  auto draw = std::make_shared<std::future<DrawResult>>(device.submit(std::move(*prepared.plan), stop));
  return std::async(std::launch::deferred, [draw, scene = std::move(prepared.scene), plan_ms = prepared.plan_ms] {
    DrawResult d = draw->get();
    RenderedFrame out;
    out.frame = std::move(d.frame);
    out.stats = std::move(d.stats);
    out.method = scene.method;
    out.solid_methods = scene.solid_methods;
    out.plan_ms = plan_ms;
    return out;
  });
}

RenderedFrame render_frame(RenderDevice& device, ResolvedScene scene, unsigned outputs, const gl::StopToken& stop) {
  return draw_frame(device, prepare_frame(std::move(scene), outputs, stop), stop);
}

std::vector<SegmentHit> intersect_hits(RenderDevice& device, const ResolvedIntersect& request,
                                       const gl::StopToken& stop, std::string* renderer) {
  if (runs_on_cpu(request.method)) {
    if (renderer) *renderer = "cpu";
    return cpu_method(request.method).intersect(request, stop);
  }
  DrawResult drawn = device.draw(plan_intersect(request, stop), stop);
  if (renderer) *renderer = drawn.stats.renderer;
  std::vector<SegmentHit> hits;
  hits.reserve(request.request.segments.size());
  for (std::size_t i = 0; i < request.request.segments.size(); ++i) hits.push_back(hit_from_frame(drawn.frame, i));
  return hits;
}

}  // namespace tpps

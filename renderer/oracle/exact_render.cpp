// Method `exact` for images: every pixel's camera ray (camera.h pixel_segment, in double)
// clipped exactly against every solid, nearest entry wins; channels as shaders/main.glsl
// writes them. Rows run in parallel; the stop token is honoured between rows.
#include <chrono>
#include <cmath>
#include <memory>

#include <glm/geometric.hpp>

#include "renderer/geometry/camera.h"
#include "renderer/oracle/exact.h"
#include "renderer/oracle/exact_solid.h"
#include "renderer/oracle/parallel_chunks.h"
#include "renderer/plan/render_plan.h"

namespace tpps {

namespace {
void put(std::vector<float>& group, std::size_t pixel, double a, double b, double c, double d) {
  if (group.empty()) return;
  float* out = group.data() + 4 * pixel;
  out[0] = static_cast<float>(a), out[1] = static_cast<float>(b), out[2] = static_cast<float>(c), out[3] = static_cast<float>(d);
}

void check_stop(const gl::StopToken& stop) {
  if (stop.cancel && stop.cancel->load()) throw gl::DrawCancelled(false);
  if (stop.deadline && std::chrono::steady_clock::now() > *stop.deadline) throw gl::DrawCancelled(true);
}
}  // namespace

Frame exact_render(const ResolvedScene& resolved, unsigned outputs, const gl::StopToken& stop) {
  const Scene& scene = resolved.scene;
  std::vector<std::unique_ptr<oracle::ExactSolid>> solids;
  for (std::size_t i = 0; i < scene.solids.size(); ++i)
    solids.push_back(std::make_unique<oracle::ExactSolid>(scene.solids[i], "solids[" + std::to_string(i) + "]"));
  const ResolvedCamera& cam = resolved.camera;
  const glm::dvec3 light =
      glm::normalize(scene.light.direction.value_or(cam.forward + 0.45 * cam.right - 0.6 * cam.up));
  const glm::dvec4& bg = scene.image.background;
  const bool want_uvw = outputs & (kOutEntry | kOutExit);

  Frame frame;
  frame.width = scene.image.width;
  frame.height = scene.image.height;
  const std::size_t floats = static_cast<std::size_t>(frame.width) * frame.height * 4;
  std::vector<float>* groups[5] = {&frame.color, &frame.depth, &frame.normal, &frame.entry, &frame.exit};
  for (int i = 0; i < 5; ++i)
    if (outputs & (1u << i)) groups[i]->assign(floats, 0.0f);

  oracle::parallel_chunks(
      static_cast<std::size_t>(frame.height), 1,
      [&](std::size_t row_begin, std::size_t row_end) {
        for (std::size_t y = row_begin; y < row_end; ++y)
          for (int x = 0; x < frame.width; ++x) {
            const std::size_t pixel = y * frame.width + x;
            const Segment seg = pixel_segment(cam, x, static_cast<int>(y));
            oracle::ExactClip best;
            int best_solid = -1;
            for (std::size_t s = 0; s < solids.size(); ++s) {
              oracle::ExactClip c = solids[s]->clip(seg.p, seg.q);
              if (c.hit && (best_solid < 0 || c.t_in < best.t_in)) best = std::move(c), best_solid = static_cast<int>(s);
            }
            if (best_solid < 0) {
              put(frame.color, pixel, bg.r, bg.g, bg.b, bg.a);
              put(frame.depth, pixel, INFINITY, -1, -1, -1);
              put(frame.normal, pixel, 0, 0, 0, 0);
              put(frame.entry, pixel, 0, 0, 0, -1);
              put(frame.exit, pixel, 0, 0, 0, -1);
              continue;
            }
            const SegmentHit h = solids[best_solid]->to_hit(best, seg.p, seg.q, want_uvw);
            const glm::dvec3 color = scene.solids[best_solid].color *
                                     (0.15 + 0.85 * std::max(glm::dot(h.normal, -light), 0.0));
            put(frame.color, pixel, color.r, color.g, color.b, 1.0);
            put(frame.depth, pixel, h.t_in * glm::length(seg.q - seg.p), h.t_in, h.t_out, best_solid);
            put(frame.normal, pixel, h.normal.x, h.normal.y, h.normal.z, 0);
            put(frame.entry, pixel, h.uvw_in.x, h.uvw_in.y, h.uvw_in.z, h.face_in);
            put(frame.exit, pixel, h.uvw_out.x, h.uvw_out.y, h.uvw_out.z, h.face_out);
          }
      },
      [&] { check_stop(stop); });
  return frame;
}

}  // namespace tpps

// The Driver's drawing passes: a ray method's tiles over its footprint (draw_tiles,
// set_footprint), a rasterized method's two depth passes, one solid per draw
// (draw_rasterized), and the clear to the miss values both start from. The rest of the Driver
// (targets, uniforms, read-back) is in driver.cpp, its programs in driver_programs.cpp.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <optional>
#include <vector>

#include "renderer/core/error.h"
#include "renderer/gl/driver.h"

namespace tpps::gl {

namespace {
using Clock = std::chrono::steady_clock;
}  // namespace

namespace {
// A footprint polygon in normalized device coordinates (x, y pairs).
std::vector<GLfloat> polygon_ndc(const std::vector<glm::dvec2>& polygon, const RenderPlan& plan) {
  std::vector<GLfloat> ndc;
  for (const glm::dvec2& p : polygon) {
    ndc.push_back(static_cast<GLfloat>(2.0 * p.x / plan.width - 1.0));
    ndc.push_back(static_cast<GLfloat>(2.0 * p.y / plan.height - 1.0));
  }
  return ndc;
}
}  // namespace

void Driver::upload_polygon(const std::vector<GLfloat>& ndc) {
  if (footprint_count_loc_ < 0) return;
  gl_.Uniform1i(footprint_count_loc_, static_cast<GLint>(ndc.size() / 2));
  if (footprint_loc_ >= 0 && !ndc.empty()) gl_.Uniform2fv(footprint_loc_, static_cast<GLsizei>(ndc.size() / 2), ndc.data());
}

void Driver::set_footprint(GLuint program, const RenderPlan& plan) {
  footprint_count_loc_ = gl_.GetUniformLocation(program, shader::kFootprintCount);
  footprint_loc_ = gl_.GetUniformLocation(program, shader::kFootprint);
  if (footprint_count_loc_ < 0) return;  // a rasterized method's vertex program
  upload_polygon(plan.footprint ? polygon_ndc(plan.footprint->polygon, plan) : std::vector<GLfloat>{});
  check("setting the footprint");
}

std::uint64_t Driver::elapsed_ns(const GLuint* pair) {
  GLuint64 t0 = 0, t1 = 0;
  gl_.GetQueryObjectui64v(pair[1], GL_QUERY_RESULT, &t1);  // waits: the commands are done
  gl_.GetQueryObjectui64v(pair[0], GL_QUERY_RESULT, &t0);
  return t1 > t0 ? t1 - t0 : 0;
}

namespace {
// Whether a draw must stop now, and if so whether for its deadline (else cancelled).
std::optional<bool> stop_requested(const StopToken& stop) {
  if (stop.cancel && stop.cancel->load()) return false;
  if (stop.deadline && Clock::now() > *stop.deadline) return true;
  return std::nullopt;
}
}  // namespace

namespace {
// The plan's u_background (transparent black when it has none).
std::array<float, 4> background_of(const RenderPlan& plan) {
  for (const UniformValue& u : plan.uniforms)
    if (u.name == shader::kBackground && u.floats.size() == 4) return {u.floats[0], u.floats[1], u.floats[2], u.floats[3]};
  return {0, 0, 0, 0};
}
}  // namespace

void Driver::clear_to_miss(const RenderPlan& plan) {
  // What main.glsl writes for a segment that misses every solid's bounds (0 iterations):
  // shader_interface.h's miss values, colour from the plan's background.
  std::array<float, 4> bg = background_of(plan);
  if (plan.outputs & kOutColor8)  // the byte encode_png writes for it (color_output.glsl)
    for (float& c : bg) c = static_cast<float>(std::lround(std::clamp(c, 0.0f, 1.0f) * 255.0f)) / 255.0f;
  else if (plan.outputs & kOutColorHalf)  // the nearest half, ties to even (color_output.glsl)
    for (float& c : bg) {
      if (c == 0.0f) continue;
      if (std::abs(c) < 6.103515625e-05f) {
        c = std::nearbyint(c * 16777216.0f) / 16777216.0f;
      } else {
        int e = 0;
        const float m = std::frexp(c, &e);
        c = std::ldexp(std::nearbyint(m * 2048.0f) / 2048.0f, e);
      }
    }
  gl_.ClearBufferfv(GL_COLOR, shader::kColor, bg.data());
  for (int i = shader::kColor + 1; i < kTargets; ++i) gl_.ClearBufferfv(GL_COLOR, i, shader::kTargets[i].miss.data());
}

std::uint64_t Driver::draw_tiles(const RenderPlan& plan, const StopToken& stop) {
  // Two tiles in flight: tile k is queued and flushed before the wait for tile k-1, so the
  // GPU (llvmpipe's threads) does not idle while the CPU checks the stop token. A stop
  // throws after the tile in flight; at most one more tile runs than was needed.
  // Timestamps around each tile (llvmpipe 22.3 reports GL_TIME_ELAPSED as a timestamp).
  auto pair_of = [this](int tile_index) { return &queries_[2 * (tile_index % 2)]; };
  // Outside the plan's footprint no segment meets a solid: clear there, shade only inside.
  const PixelRect area = plan.footprint ? plan.footprint->rect : PixelRect{0, 0, plan.width, plan.height};
  const std::size_t corners = plan.footprint ? plan.footprint->polygon.size() : 0;
  const GLsizei vertices = corners >= 3 ? 3 * static_cast<GLsizei>(corners - 2) : 3;  // (an empty footprint draws nothing)
  if (plan.footprint) clear_to_miss(plan);
  std::vector<std::vector<GLfloat>> parts;  // plan.footprint_parts in NDC
  for (const ScreenFootprint& part : plan.footprint_parts) parts.push_back(polygon_ndc(part.polygon, plan));
  gl_.Enable(GL_SCISSOR_TEST);
  std::uint64_t gpu_ns = 0;
  const int tile = std::max(4, plan.tile_size);
  int issued = 0;
  for (int y = area.y; y < area.y + area.height; y += tile) {
    for (int x = area.x; x < area.x + area.width; x += tile) {
      if (const std::optional<bool> deadline = stop_requested(stop)) {
        if (issued > 0) elapsed_ns(pair_of(issued - 1));  // let the tile in flight finish
        gl_.Disable(GL_SCISSOR_TEST);
        throw DrawCancelled(*deadline);
      }
      GLuint* pair = pair_of(issued);
      const int tw = std::min(tile, area.x + area.width - x), th = std::min(tile, area.y + area.height - y);
      gl_.Scissor(x, y, tw, th);
      gl_.QueryCounter(pair[0], GL_TIMESTAMP);
      if (parts.empty()) gl_.DrawArrays(GL_TRIANGLES, 0, vertices);
      for (std::size_t k = 0; k < parts.size(); ++k) {  // each solid's own polygon, where it meets the tile
        const PixelRect& r = plan.footprint_parts[k].rect;
        if (r.x >= x + tw || r.x + r.width <= x || r.y >= y + th || r.y + r.height <= y) continue;
        upload_polygon(parts[k]);
        gl_.DrawArrays(GL_TRIANGLES, 0, 3 * static_cast<GLsizei>(parts[k].size() / 2 - 2));
      }
      gl_.QueryCounter(pair[1], GL_TIMESTAMP);
      gl_.Flush();
      if (issued > 0) gpu_ns += elapsed_ns(pair_of(issued - 1));
      ++issued;
    }
  }
  if (issued > 0) gpu_ns += elapsed_ns(pair_of(issued - 1));
  gl_.Disable(GL_SCISSOR_TEST);
  return gpu_ns;
}

std::uint64_t Driver::draw_rasterized(const RenderPlan& plan, const std::vector<GLuint>& programs,
                                      const StopToken& stop) {
  const std::size_t solids = plan.solid_program.empty() ? plan.solid_draws.size() : plan.solid_program.size();
  if (solids > 255) throw InternalError("more solids than an 8-bit stencil can tell apart");
  clear_to_miss(plan);  // pixels no triangle covers
  // Channels each pass may write: the nearest surface everything (its exit channels are
  // overwritten by the exit pass, except for a solid drawn in the entry pass only, whose
  // fragments write its exit); the farthest only the exit (target 4), t_out (target 1 .z) and
  // the first interval's end (target 5 .x).
  const bool exit_pass[kTargets][4] = {{false, false, false, false}, {false, false, true, false},
                                       {false, false, false, false}, {false, false, false, false},
                                       {true, true, true, true},     {true, false, false, false},
                                       {false, false, false, false}};
  gl_.Enable(GL_DEPTH_TEST);
  gl_.Enable(GL_STENCIL_TEST);
  gl_.DepthMask(GL_TRUE);
  std::uint64_t gpu_ns = 0;
  // One draw per solid, so the stencil can hold which solid is nearest: the entry pass writes
  // s + 1 where solid s wins the depth test, and the exit pass draws solid s only there, so
  // t_out is the exit of the solid hit (api.md), not the farthest surface of all. In scene
  // order (ties: the lower index wins, as in main.glsl), switching programs where the solids'
  // programs differ.
  const float far_depth[2] = {1.0f, 0.0f};
  gl_.ClearBufferfi(GL_DEPTH_STENCIL, 0, far_depth[0], 0);
  // The exit pass writes only t_out, the exit's parameters and face and the first interval's
  // end: a request that reads none of them (every image: no PNG or EXR channel holds them)
  // draws the entry pass alone; traces that read them (accuracy, peer, bench) draw both.
  const int passes = draws_exit_pass(plan.outputs) ? 2 : 1;
  for (int pass = 0; pass < passes && !stop_requested(stop); ++pass) {
    for (GLuint program : programs) {  // which root a fragment keeps (raster-newton)
      const GLint pass_loc = gl_.GetUniformLocation(program, shader::kRasterPass);
      if (pass_loc < 0) continue;
      gl_.UseProgram(program);
      gl_.Uniform1i(pass_loc, pass);
    }
    if (pass == 1) gl_.ClearBufferfv(GL_DEPTH, 0, &far_depth[1]);
    gl_.DepthFunc(pass == 0 ? GL_LESS : GL_GREATER);
    gl_.StencilOp(GL_KEEP, GL_KEEP, pass == 0 ? GL_REPLACE : GL_KEEP);
    for (int i = 0; i < kTargets; ++i) {
      const bool* m = exit_pass[i];
      if (pass == 0) gl_.ColorMaski(i, GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
      else gl_.ColorMaski(i, m[0], m[1], m[2], m[3]);
    }
    gl_.QueryCounter(queries_[0], GL_TIMESTAMP);
    GLuint current = 0;
    for (std::size_t s = 0; s < solids && !stop_requested(stop); ++s) {
      const int g = plan.solid_program.empty() ? 0 : plan.solid_program[s];
      const int local = plan.solid_program.empty() ? static_cast<int>(s) : plan.solid_local[s];
      const RenderPlan& part = g == 0 ? plan : plan.more_programs[static_cast<std::size_t>(g - 1)];
      if (pass == 1 && part.solid_entry_only[static_cast<std::size_t>(local)]) continue;
      const GLuint program = programs[static_cast<std::size_t>(g)];
      if (program != current) gl_.UseProgram(current = program);
      gl_.StencilFunc(pass == 0 ? GL_ALWAYS : GL_EQUAL, static_cast<GLint>(s + 1), 0xff);
      if (const GLint loc = gl_.GetUniformLocation(program, "u_solid"); loc >= 0) gl_.Uniform1i(loc, local);
      if (const GLint loc = gl_.GetUniformLocation(program, "u_solid_id"); loc >= 0)
        gl_.Uniform1i(loc, static_cast<GLint>(s));
      for (const VertexRange& r : part.solid_draws[static_cast<std::size_t>(local)])
        gl_.DrawArrays(GL_TRIANGLES, r.first, r.count);
    }
    gl_.QueryCounter(queries_[1], GL_TIMESTAMP);
    gpu_ns += elapsed_ns(queries_);
  }
  gl_.UseProgram(programs.front());
  for (int i = 0; i < kTargets; ++i) gl_.ColorMaski(i, GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  gl_.Disable(GL_STENCIL_TEST);
  gl_.Disable(GL_DEPTH_TEST);
  if (const std::optional<bool> deadline = stop_requested(stop)) throw DrawCancelled(*deadline);
  return gpu_ns;
}

}  // namespace tpps::gl

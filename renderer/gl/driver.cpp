#include "renderer/gl/driver.h"

#include <algorithm>
#include <cstring>

#include "renderer/error.h"
#include "renderer/gl/glsl_validate.h"

namespace tpps::gl {

namespace {
using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}
constexpr std::size_t kMaxCachedPrograms = 64;
}  // namespace

Driver::Driver(std::unique_ptr<Platform> platform)
    : platform_(std::move(platform)), gl_(load_gl_api(*platform_)) {
  auto str = [&](GLenum e) {
    const GLubyte* s = gl_.GetString(e);
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
  };
  renderer_ = str(GL_RENDERER);
  version_ = str(GL_VERSION);
  gl_.GenVertexArrays(1, &vao_);
  gl_.GenFramebuffers(1, &fbo_);
  gl_.GenQueries(2, queries_);
  check("creating driver objects");
}

Driver::~Driver() {
  for (auto& [key, program] : programs_) gl_.DeleteProgram(program);
  if (target_w_) gl_.DeleteTextures(kTargets, targets_);
  if (segment_textures_[0]) gl_.DeleteTextures(2, segment_textures_);
  gl_.DeleteQueries(2, queries_);
  gl_.DeleteFramebuffers(1, &fbo_);
  gl_.DeleteVertexArrays(1, &vao_);
}

void Driver::check(const char* what) {
  GLenum e = gl_.GetError();
  if (e != GL_NO_ERROR) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "0x%04x", e);
    throw InternalError(std::string("GL error ") + buf + " while " + what);
  }
}

namespace {
GLuint compile_stage(const GlApi& gl, GLenum stage, const std::string& source) {
  GLuint shader = gl.CreateShader(stage);
  const char* text = source.c_str();
  gl.ShaderSource(shader, 1, &text, nullptr);
  gl.CompileShader(shader);
  GLint ok = 0;
  gl.GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096] = {};
    gl.GetShaderInfoLog(shader, sizeof log - 1, nullptr, log);
    gl.DeleteShader(shader);
    throw InternalError(std::string("the GL driver rejected a validated program: ") + log);
  }
  return shader;
}
}  // namespace

GLuint Driver::program_for(const RenderPlan& plan, DrawStats& stats) {
  if (auto it = programs_.find(plan.program_key); it != programs_.end()) {
    stats.cache_hit = true;
    return it->second;
  }
  const auto start = Clock::now();
  validate_glsl(plan.vertex_source, false);
  validate_glsl(plan.fragment_source, true);
  GLuint vs = compile_stage(gl_, GL_VERTEX_SHADER, plan.vertex_source);
  GLuint fs = 0;
  try {
    fs = compile_stage(gl_, GL_FRAGMENT_SHADER, plan.fragment_source);
  } catch (...) {
    gl_.DeleteShader(vs);
    throw;
  }
  GLuint program = gl_.CreateProgram();
  gl_.AttachShader(program, vs);
  gl_.AttachShader(program, fs);
  gl_.LinkProgram(program);
  gl_.DeleteShader(vs);
  gl_.DeleteShader(fs);
  GLint ok = 0;
  gl_.GetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[4096] = {};
    gl_.GetProgramInfoLog(program, sizeof log - 1, nullptr, log);
    gl_.DeleteProgram(program);
    throw InternalError(std::string("linking the program failed: ") + log);
  }
  if (programs_.size() >= kMaxCachedPrograms) {  // bounded cache: start over
    for (auto& [key, p] : programs_) gl_.DeleteProgram(p);
    programs_.clear();
  }
  programs_[plan.program_key] = program;
  stats.cache_hit = false;
  stats.compile_ms = ms_since(start);
  check("compiling the program");
  return program;
}

void Driver::ensure_targets(int width, int height) {
  if (width == target_w_ && height == target_h_) return;
  if (target_w_) gl_.DeleteTextures(kTargets, targets_);
  gl_.GenTextures(kTargets, targets_);
  gl_.BindFramebuffer(GL_FRAMEBUFFER, fbo_);
  for (int i = 0; i < kTargets; ++i) {
    gl_.BindTexture(GL_TEXTURE_2D, targets_[i]);
    gl_.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, width, height, 0, GL_RGBA, GL_FLOAT, nullptr);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    gl_.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0 + i, GL_TEXTURE_2D, targets_[i], 0);
  }
  GLenum buffers[kTargets];
  for (int i = 0; i < kTargets; ++i) buffers[i] = GL_COLOR_ATTACHMENT0 + i;
  gl_.DrawBuffers(kTargets, buffers);
  GLenum status = gl_.CheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    gl_.DeleteTextures(kTargets, targets_);
    target_w_ = target_h_ = 0;
    throw InternalError("float render targets " + std::to_string(width) + "x" +
                        std::to_string(height) + " are not supported (framebuffer incomplete)");
  }
  target_w_ = width;
  target_h_ = height;
  check("allocating render targets");
}

void Driver::upload_segments(const RenderPlan& plan) {
  if (plan.segment_p.empty()) return;
  if (!segment_textures_[0]) gl_.GenTextures(2, segment_textures_);
  const std::vector<float>* data[2] = {&plan.segment_p, &plan.segment_q};
  for (int i = 0; i < 2; ++i) {
    gl_.ActiveTexture(GL_TEXTURE0 + i);
    gl_.BindTexture(GL_TEXTURE_2D, segment_textures_[i]);
    gl_.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, plan.width, plan.height, 0, GL_RGBA, GL_FLOAT,
                   data[i]->data());
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  }
  gl_.ActiveTexture(GL_TEXTURE0);
  check("uploading segments");
}

void Driver::set_uniforms(GLuint program, const RenderPlan& plan) {
  for (const UniformValue& u : plan.uniforms) {
    GLint loc = gl_.GetUniformLocation(program, u.name.c_str());
    if (loc < 0) continue;  // not used by this method: the compiler removed it
    const GLsizei count = static_cast<GLsizei>(
        (u.is_int ? u.ints.size() : u.floats.size()) / static_cast<std::size_t>(u.components));
    if (u.is_int) {
      const GLint* v = u.ints.data();
      switch (u.components) {
        case 1: gl_.Uniform1iv(loc, count, v); break;
        case 2: gl_.Uniform2iv(loc, count, v); break;
        case 3: gl_.Uniform3iv(loc, count, v); break;
        default: gl_.Uniform4iv(loc, count, v); break;
      }
    } else {
      const GLfloat* v = u.floats.data();
      switch (u.components) {
        case 1: gl_.Uniform1fv(loc, count, v); break;
        case 2: gl_.Uniform2fv(loc, count, v); break;
        case 3: gl_.Uniform3fv(loc, count, v); break;
        default: gl_.Uniform4fv(loc, count, v); break;
      }
    }
  }
  if (GLint loc = gl_.GetUniformLocation(program, "u_seg_p"); loc >= 0) gl_.Uniform1i(loc, 0);
  if (GLint loc = gl_.GetUniformLocation(program, "u_seg_q"); loc >= 0) gl_.Uniform1i(loc, 1);
  check("setting uniforms");
}

Frame Driver::draw(const RenderPlan& plan, const StopToken& stop, DrawStats& stats) {
  stats.renderer = renderer_;
  stats.backend = to_string(platform_->kind());
  GLuint program = program_for(plan, stats);
  ensure_targets(plan.width, plan.height);
  upload_segments(plan);
  gl_.UseProgram(program);
  set_uniforms(program, plan);
  gl_.BindFramebuffer(GL_FRAMEBUFFER, fbo_);
  {  // draw only into the targets this plan reads back (fewer stores per fragment)
    GLenum buffers[kTargets];
    for (int i = 0; i < kTargets; ++i) {
      const unsigned bit = i < 5 ? (1u << i) : unsigned(kOutIntervals);
      buffers[i] = (i == 0 || (plan.outputs & bit)) ? GL_COLOR_ATTACHMENT0 + i : GL_NONE;
    }
    gl_.DrawBuffers(kTargets, buffers);
  }
  gl_.BindVertexArray(vao_);
  gl_.Viewport(0, 0, plan.width, plan.height);
  gl_.Enable(GL_SCISSOR_TEST);

  const auto start = Clock::now();
  std::uint64_t gpu_ns_total = 0;
  const int tile = std::max(16, plan.tile_size);
  for (int y = 0; y < plan.height; y += tile) {
    for (int x = 0; x < plan.width; x += tile) {
      if (stop.cancel && stop.cancel->load()) throw DrawCancelled(false);
      if (stop.deadline && Clock::now() > *stop.deadline) throw DrawCancelled(true);
      gl_.Scissor(x, y, std::min(tile, plan.width - x), std::min(tile, plan.height - y));
      // Timestamps around each tile (llvmpipe 22.3 reports GL_TIME_ELAPSED as a timestamp).
      gl_.QueryCounter(queries_[0], GL_TIMESTAMP);
      gl_.DrawArrays(GL_TRIANGLES, 0, 3);
      gl_.QueryCounter(queries_[1], GL_TIMESTAMP);
      GLuint64 t0 = 0, t1 = 0;
      gl_.GetQueryObjectui64v(queries_[1], GL_QUERY_RESULT, &t1);  // waits: the tile is done
      gl_.GetQueryObjectui64v(queries_[0], GL_QUERY_RESULT, &t0);
      if (t1 > t0) gpu_ns_total += t1 - t0;
    }
  }
  gl_.Disable(GL_SCISSOR_TEST);
  gl_.Finish();
  stats.render_ms = ms_since(start);
  stats.gpu_ms = static_cast<double>(gpu_ns_total) / 1e6;
  check("drawing");

  const auto read_start = Clock::now();
  Frame frame;
  frame.width = plan.width;
  frame.height = plan.height;
  // Groups in target order; the interval group spans targets 5 and 6 (interleaved per pixel).
  std::vector<float>* groups[6] = {&frame.color, &frame.depth, &frame.normal, &frame.entry, &frame.exit, &frame.more};
  const std::size_t row_floats = static_cast<std::size_t>(plan.width) * 4;
  const std::size_t pixels = static_cast<std::size_t>(plan.width) * plan.height;
  std::vector<float> rows(row_floats * plan.height);
  gl_.PixelStorei(GL_PACK_ALIGNMENT, 4);
  auto read_target = [&](int target, float* out, std::size_t stride, std::size_t offset) {
    gl_.ReadBuffer(GL_COLOR_ATTACHMENT0 + target);
    gl_.ReadPixels(0, 0, plan.width, plan.height, GL_RGBA, GL_FLOAT, rows.data());
    for (int y = 0; y < plan.height; ++y) {
      const int src_row = plan.flip_rows ? plan.height - 1 - y : y;
      const float* src = rows.data() + row_floats * src_row;
      for (int x = 0; x < plan.width; ++x)
        std::memcpy(out + (static_cast<std::size_t>(y) * plan.width + x) * stride + offset, src + 4 * x,
                    4 * sizeof(float));
    }
  };
  for (int i = 0; i < 5; ++i) {
    if (!(plan.outputs & (1u << i))) continue;
    groups[i]->resize(pixels * 4);
    read_target(i, groups[i]->data(), 4, 0);
  }
  if (plan.outputs & kOutIntervals) {
    frame.more.resize(pixels * 8);
    read_target(5, frame.more.data(), 8, 0);
    read_target(6, frame.more.data(), 8, 4);
  }
  check("reading back");
  stats.readback_ms = ms_since(read_start);
  return frame;
}

}  // namespace tpps::gl

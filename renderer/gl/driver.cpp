#include "renderer/gl/driver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <utility>

#include "renderer/core/error.h"
#include "renderer/image/frame_pool.h"

namespace tpps::gl {

namespace {
using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}
constexpr GLenum kPackInvertMesa = 0x8758;  // GL_PACK_INVERT_MESA (GL_MESA_pack_invert)
constexpr GLenum kFragmentShaderInvocations = 0x82F4;  // GL_FRAGMENT_SHADER_INVOCATIONS (GL 4.6)
}  // namespace

Driver::Driver(std::unique_ptr<Platform> platform, const std::string& program_cache_dir)
    : platform_(std::move(platform)), gl_(load_gl_api(*platform_)) {
  const auto start = Clock::now();  // (load_gl_api before it: ~70 lookups, well under 1 ms)
  auto str = [&](GLenum e) {
    const GLubyte* s = gl_.GetString(e);
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
  };
  renderer_ = str(GL_RENDERER);
  version_ = str(GL_VERSION);
  vendor_ = str(GL_VENDOR);
  if (!program_cache_dir.empty()) {
    disk_.emplace(program_cache_dir);
    gl_.GetIntegerv(GL_NUM_PROGRAM_BINARY_FORMATS, &binary_formats_);
  }
  gl_.GenVertexArrays(1, &vao_);
  gl_.GenFramebuffers(1, &fbo_);
  gl_.GenQueries(4, queries_);
  check("creating driver objects");
  gl_.PixelStorei(kPackInvertMesa, GL_TRUE);  // an unknown enum: GL_INVALID_ENUM, nothing set
  pack_invert_ = gl_.GetError() == GL_NO_ERROR;
  if (pack_invert_) gl_.PixelStorei(kPackInvertMesa, GL_FALSE);
  gl_.GenQueries(1, &invocations_query_);  // a driver without the statistics query: GL_INVALID_ENUM, none counted
  gl_.BeginQuery(kFragmentShaderInvocations, invocations_query_);
  gl_.EndQuery(kFragmentShaderInvocations);
  counts_invocations_ = gl_.GetError() == GL_NO_ERROR;
  for (int k = 0; k < 8 && gl_.GetError() != GL_NO_ERROR; ++k) {
  }
  context_times_ = platform_->times;
  context_times_.driver_ms = ms_since(start);
  context_times_.total_ms += context_times_.driver_ms;
}

Driver::~Driver() {
  for (auto& [key, cached] : programs_) gl_.DeleteProgram(cached.program);
  for (auto& [key, texture] : textures_) gl_.DeleteTextures(1, &texture);
  if (segment_textures_[0]) gl_.DeleteTextures(2, segment_textures_);
  gl_.DeleteQueries(4, queries_);
  gl_.DeleteQueries(1, &invocations_query_);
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

void Driver::ensure_targets(int width, int height) {
  if (width == target_w_ && height == target_h_) return;
  gl_.BindFramebuffer(GL_FRAMEBUFFER, fbo_);
  for (int i = 0; i <= kTargets; ++i)
    if (attached_[i]) {
      const GLenum point = i < kTargets ? GL_COLOR_ATTACHMENT0 + i : GL_DEPTH_STENCIL_ATTACHMENT;
      gl_.FramebufferTexture2D(GL_FRAMEBUFFER, point, GL_TEXTURE_2D, 0, 0);
      attached_[i] = 0;
    }
  for (auto& [key, texture] : textures_) gl_.DeleteTextures(1, &texture);
  textures_.clear();
  target_w_ = width;
  target_h_ = height;
  check("resizing render targets");
}

GLuint Driver::target_texture(int location, GLenum internal_format) {
  GLuint& texture = textures_[{location, internal_format}];
  if (texture) return texture;
  gl_.GenTextures(1, &texture);
  gl_.BindTexture(GL_TEXTURE_2D, texture);
  switch (internal_format) {
    case GL_RGBA8: gl_.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, target_w_, target_h_, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr); break;
    case GL_RGBA16F: gl_.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA16F, target_w_, target_h_, 0, GL_RGBA, GL_HALF_FLOAT, nullptr); break;
    case GL_R32F: gl_.TexImage2D(GL_TEXTURE_2D, 0, GL_R32F, target_w_, target_h_, 0, GL_RED, GL_FLOAT, nullptr); break;
    case GL_DEPTH32F_STENCIL8:
      gl_.TexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH32F_STENCIL8, target_w_, target_h_, 0, GL_DEPTH_STENCIL,
                     GL_FLOAT_32_UNSIGNED_INT_24_8_REV, nullptr);
      break;
    default: gl_.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, target_w_, target_h_, 0, GL_RGBA, GL_FLOAT, nullptr); break;
  }
  gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  check("allocating a render target");
  return texture;
}

namespace {
// The internal format of colour location `i` for `outputs`, or 0 when the plan does not draw there.
GLenum target_format(unsigned outputs, int i) {
  switch (i) {
    case shader::kColor:
      return (outputs & kOutColor8) ? GL_RGBA8 : (outputs & kOutColorHalf) ? GL_RGBA16F : (outputs & kOutColor) ? GL_RGBA32F : 0;
    case shader::kDepth: return (outputs & kOutDepth) ? GL_RGBA32F : (outputs & kOutZ) ? GL_R32F : 0;  // Z alone: one float
    case shader::kMore0:
    case shader::kMore1: return (outputs & kOutIntervals) ? GL_RGBA32F : 0;
    default: return (outputs & (1u << i)) ? GL_RGBA32F : 0;
  }
}
}  // namespace

void Driver::attach_targets(const RenderPlan& plan) {
  gl_.BindFramebuffer(GL_FRAMEBUFFER, fbo_);
  bool changed = false;
  GLenum buffers[kTargets];
  for (int i = 0; i <= kTargets; ++i) {
    const GLenum format = i < kTargets ? target_format(plan.outputs, i) : plan.rasterized ? GL_DEPTH32F_STENCIL8 : 0;
    if (i < kTargets) buffers[i] = format ? GL_COLOR_ATTACHMENT0 + i : GL_NONE;
    if (!format) continue;  // an attachment nobody draws into may stay: its draw buffer is GL_NONE
    const GLuint texture = target_texture(i < kTargets ? i : -1, format);
    if (attached_[i] == texture) continue;
    gl_.FramebufferTexture2D(GL_FRAMEBUFFER, i < kTargets ? GL_COLOR_ATTACHMENT0 + i : GL_DEPTH_STENCIL_ATTACHMENT,
                             GL_TEXTURE_2D, texture, 0);
    attached_[i] = texture;
    changed = true;
  }
  gl_.DrawBuffers(kTargets, buffers);
  if (changed && gl_.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw InternalError("render targets " + std::to_string(target_w_) + "x" + std::to_string(target_h_) +
                        " are not supported (framebuffer incomplete)");
  check("attaching render targets");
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
    const std::size_t values = u.is_int ? u.ints.size() : u.is_double ? u.doubles.size() : u.floats.size();
    const GLsizei count = static_cast<GLsizei>(values / static_cast<std::size_t>(u.components));
    if (u.is_double) {
      const GLdouble* v = u.doubles.data();
      switch (u.components) {
        case 1: gl_.Uniform1dv(loc, count, v); break;
        case 2: gl_.Uniform2dv(loc, count, v); break;
        case 3: gl_.Uniform3dv(loc, count, v); break;
        default: gl_.Uniform4dv(loc, count, v); break;
      }
    } else if (u.is_int) {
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
  if (GLint loc = gl_.GetUniformLocation(program, shader::kSegmentP); loc >= 0) gl_.Uniform1i(loc, 0);
  if (GLint loc = gl_.GetUniformLocation(program, shader::kSegmentQ); loc >= 0) gl_.Uniform1i(loc, 1);
  check("setting uniforms");
}

Frame Driver::draw(const RenderPlan& plan, const StopToken& stop, DrawStats& stats) {
  stats.renderer = renderer_;
  stats.backend = to_string(platform_->kind());
  stats.context = std::exchange(context_times_, ContextTimes{});  // the first draw only
  GLuint program = program_for(plan, stats);
  std::vector<GLuint> programs{program};  // a rasterized scene of several programs: the others after
  for (const RenderPlan& more : plan.more_programs) {
    DrawStats own;
    programs.push_back(program_for(more, own));
    stats.compile_ms += own.compile_ms;
    stats.validate_ms += own.validate_ms;
    stats.cache_hit = stats.cache_hit && own.cache_hit;
    stats.programs_added += own.programs_added;
    if (own.program_source == "compiled") stats.program_source = own.program_source;
  }
  ensure_targets(plan.width, plan.height);
  attach_targets(plan);  // only the targets this plan reads back (fewer stores per fragment)
  upload_segments(plan);  // after: attaching may bind textures on unit 0
  for (std::size_t k = 0; k < plan.more_programs.size(); ++k) {
    gl_.UseProgram(programs[k + 1]);
    set_uniforms(programs[k + 1], plan.more_programs[k]);
  }
  gl_.UseProgram(program);
  set_uniforms(program, plan);
  set_footprint(program, plan);
  gl_.BindVertexArray(vao_);
  gl_.Viewport(0, 0, plan.width, plan.height);
  const auto start = Clock::now();
  std::uint64_t gpu_ns = 0;
  {
    // Counted around every draw of the plan; ended also when a draw stops (cancel, deadline).
    struct Counting {
      GlApi& gl;
      bool on;
      ~Counting() {
        if (on) gl.EndQuery(kFragmentShaderInvocations);
      }
    } counting{gl_, counts_invocations_};
    if (counting.on) gl_.BeginQuery(kFragmentShaderInvocations, invocations_query_);
    gpu_ns = plan.rasterized ? draw_rasterized(plan, programs, stop) : draw_tiles(plan, stop);
  }
  if (counts_invocations_) {
    GLuint64 n = 0;
    gl_.GetQueryObjectui64v(invocations_query_, GL_QUERY_RESULT, &n);
    stats.fragment_invocations = static_cast<long long>(n);
  }
  const double whole = static_cast<double>(plan.width) * plan.height;
  double shaded = plan.footprint ? plan.footprint->area() : whole;
  if (!plan.footprint_parts.empty()) {
    shaded = 0.0;
    for (const ScreenFootprint& part : plan.footprint_parts) shaded += part.area();
  }
  stats.shaded_pixels = plan.rasterized ? 0 : std::llround(std::min(shaded, whole));
  gl_.Finish();
  stats.render_ms = ms_since(start);
  stats.gpu_ms = static_cast<double>(gpu_ns) / 1e6;
  check("drawing");

  const auto read_start = Clock::now();
  Frame frame;
  read_back(plan, frame);
  check("reading back");
  stats.readback_ms = ms_since(read_start);
  return frame;
}

namespace {
// Reverses the order of `rows` rows of `row_bytes` each, in place.
void flip_in_place(void* data, std::size_t row_bytes, int rows) {
  std::vector<unsigned char> tmp(row_bytes);
  auto* bytes = static_cast<unsigned char*>(data);
  for (int y = 0; y < rows / 2; ++y) {
    unsigned char* a = bytes + row_bytes * y;
    unsigned char* b = bytes + row_bytes * (rows - 1 - y);
    std::memcpy(tmp.data(), a, row_bytes);
    std::memcpy(a, b, row_bytes);
    std::memcpy(b, tmp.data(), row_bytes);
  }
}
}  // namespace

void Driver::read_back(const RenderPlan& plan, Frame& frame) {
  frame.width = plan.width;
  frame.height = plan.height;
  const std::size_t w = static_cast<std::size_t>(plan.width);
  const std::size_t pixels = w * plan.height;
  gl_.PixelStorei(GL_PACK_ALIGNMENT, 4);  // every row below is a multiple of 4 bytes
  // Each target straight into its frame buffer at the width asked for; images get their rows
  // reversed by the GL while it packs (GL_MESA_pack_invert) or by one row swap here.
  const bool invert = plan.flip_rows && pack_invert_;
  if (invert) gl_.PixelStorei(kPackInvertMesa, GL_TRUE);
  auto read = [&](int target, GLenum format, GLenum type, void* out, std::size_t row_bytes) {
    gl_.ReadBuffer(GL_COLOR_ATTACHMENT0 + target);
    gl_.ReadPixels(0, 0, plan.width, plan.height, format, type, out);
    if (plan.flip_rows && !invert) flip_in_place(out, row_bytes, plan.height);
  };
  if (plan.outputs & kOutColor8) {
    frame_pool().take(frame.color8, pixels * 4);
    read(shader::kColor, GL_RGBA, GL_UNSIGNED_BYTE, frame.color8.data(), w * 4);
  } else if (plan.outputs & kOutColorHalf) {
    frame_pool().take(frame.color16, pixels * 4);
    read(shader::kColor, GL_RGBA, GL_HALF_FLOAT, frame.color16.data(), w * 8);
  } else if (plan.outputs & kOutColor) {
    frame_pool().take(frame.color, pixels * 4);
    read(shader::kColor, GL_RGBA, GL_FLOAT, frame.color.data(), w * 16);
  }
  if (plan.outputs & kOutZ) {
    frame_pool().take(frame.z, pixels);
    read(shader::kDepth, GL_RED, GL_FLOAT, frame.z.data(), w * 4);
  }
  std::vector<float>* groups[5] = {nullptr, &frame.depth, &frame.normal, &frame.entry, &frame.exit};
  for (int i = 1; i < 5; ++i) {
    if (!(plan.outputs & (1u << i))) continue;
    frame_pool().take(*groups[i], pixels * 4);
    read(i, GL_RGBA, GL_FLOAT, groups[i]->data(), w * 16);
  }
  if (invert) gl_.PixelStorei(kPackInvertMesa, GL_FALSE);
  if (plan.outputs & kOutIntervals) {  // targets 5 and 6 interleaved per pixel (8 floats)
    frame_pool().take(frame.more, pixels * 8);
    std::vector<float> rows(pixels * 4);
    for (int t = 0; t < 2; ++t) {
      gl_.ReadBuffer(GL_COLOR_ATTACHMENT0 + shader::kMore0 + t);
      gl_.ReadPixels(0, 0, plan.width, plan.height, GL_RGBA, GL_FLOAT, rows.data());
      for (int y = 0; y < plan.height; ++y) {
        const int src_row = plan.flip_rows ? plan.height - 1 - y : y;
        const float* src = rows.data() + w * 4 * src_row;
        float* dst = frame.more.data() + w * 8 * y + 4 * t;
        for (std::size_t x = 0; x < w; ++x) std::memcpy(dst + 8 * x, src + 4 * x, 4 * sizeof(float));
      }
    }
  }
}

}  // namespace tpps::gl

// The Driver's programs: the one a plan draws with, from this context's memory, the
// persistent program cache on disk, or compiled (and validated with glslang) and stored there.
// The rest of the Driver (context set-up, targets, uniforms, read-back) is in driver.cpp, its
// drawing passes in driver_passes.cpp.
#include <algorithm>
#include <chrono>
#include <future>
#include <optional>
#include <string>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include "renderer/core/error.h"
#include "renderer/gl/driver.h"
#include "renderer/gl/glsl_validate.h"

namespace tpps::gl {

namespace {
using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}
constexpr std::size_t kMaxCachedPrograms = 24;

// Gives freed heap pages back to the system (glibc keeps them otherwise: a compiled and
// deleted llvmpipe program leaves megabytes of free heap behind, which the soak saw as
// RSS growth).
void return_free_heap() {
#ifdef __GLIBC__
  malloc_trim(0);
#endif
}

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
    stats.program_source = "memory";
    it->second.last_used = ++use_clock_;
    return it->second.program;
  }
  const auto start = Clock::now();
  GLuint program = 0;
  bool validated = false;
  std::optional<ProgramKey> key;
  if (disk_) {
    // Everything a binary's validity depends on: tpps (entry semantics), the context
    // (backend, driver strings), the program's sources.
    key = program_key({TPPS_VERSION, to_string(platform_->kind()), vendor_, renderer_, version_,
                       plan.vertex_source, plan.fragment_source});
    program = program_from_disk(*key, validated);
  }
  if (program) {
    stats.program_source = "disk";
  } else {
    program = compile_program(plan, validated, stats);
    stats.program_source = "compiled";
    // (A validated-only entry is rewritten only when a binary can now be added.)
    if (key && (!validated || binary_formats_ > 0)) store_on_disk(*key, program);
  }
  if (programs_.size() >= kMaxCachedPrograms) {  // bounded cache: evict the least recently used
    auto oldest = std::min_element(programs_.begin(), programs_.end(), [](const auto& a, const auto& b) {
      return a.second.last_used < b.second.last_used;
    });
    gl_.DeleteProgram(oldest->second.program);
    programs_.erase(oldest);
    gl_.Finish();  // llvmpipe frees the program's code once no draw uses it
    return_free_heap();
  }
  programs_[plan.program_key] = {program, ++use_clock_};
  stats.cache_hit = false;
  ++stats.programs_added;
  stats.compile_ms = ms_since(start);
  check("compiling the program");
  return program;
}

GLuint Driver::program_from_disk(const ProgramKey& key, bool& validated) {
  DiskProgramCache::Lookup found = disk_->load(key);
  // A bad entry (truncated, flipped, foreign) vouches for nothing: full compile, rewritten.
  validated = found.status == DiskProgramCache::Status::Hit;
  if (!validated || found.entry.binary_format == 0) return 0;
  GLuint program = gl_.CreateProgram();
  gl_.ProgramBinary(program, found.entry.binary_format, found.entry.binary.data(),
                    static_cast<GLsizei>(found.entry.binary.size()));
  GLint ok = 0;
  gl_.GetProgramiv(program, GL_LINK_STATUS, &ok);
  while (gl_.GetError() != GL_NO_ERROR) {  // a format the driver no longer offers: GL_INVALID_ENUM
    ok = 0;
  }
  if (ok) return program;
  gl_.DeleteProgram(program);  // refused (another driver build): compiled again and replaced
  return 0;
}

GLuint Driver::compile_program(const RenderPlan& plan, bool validated, DrawStats& stats) {
  // glslang's first parse in a process costs more than the driver's whole compile, and the
  // two are independent: validate on a second thread while the driver compiles. A glslang
  // error still wins (it quotes the generated line); a cache entry skips it.
  std::future<double> validation;
  if (!validated) {
    validation = std::async(std::launch::async, [&plan] {
      const auto start = Clock::now();
      validate_glsl(plan.vertex_source, false);
      validate_glsl(plan.fragment_source, true);
      return ms_since(start);
    });
  }
  GLuint program = 0;
  try {
    GLuint vs = compile_stage(gl_, GL_VERTEX_SHADER, plan.vertex_source);
    GLuint fs = 0;
    try {
      fs = compile_stage(gl_, GL_FRAGMENT_SHADER, plan.fragment_source);
    } catch (...) {
      gl_.DeleteShader(vs);
      throw;
    }
    program = gl_.CreateProgram();
    if (disk_ && binary_formats_ > 0) gl_.ProgramParameteri(program, GL_PROGRAM_BINARY_RETRIEVABLE_HINT, GL_TRUE);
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
  } catch (...) {
    if (validation.valid()) validation.get();  // throws glslang's message when it has one
    throw;
  }
  if (validation.valid()) {
    try {
      stats.validate_ms = validation.get();
    } catch (...) {
      gl_.DeleteProgram(program);
      throw;
    }
  }
  return program;
}

void Driver::store_on_disk(const ProgramKey& key, GLuint program) {
  ProgramEntry entry;  // without a binary format: records only that the sources validated
  if (binary_formats_ > 0) {
    GLint length = 0;
    gl_.GetProgramiv(program, GL_PROGRAM_BINARY_LENGTH, &length);
    if (length > 0) {
      entry.binary.resize(static_cast<std::size_t>(length));
      GLenum format = 0;
      GLsizei written = 0;
      gl_.GetProgramBinary(program, length, &written, &format, entry.binary.data());
      entry.binary.resize(written > 0 ? static_cast<std::size_t>(written) : 0);
      entry.binary_format = entry.binary.empty() ? 0 : format;
    }
    while (gl_.GetError() != GL_NO_ERROR) {  // a driver that cannot retrieve this one: no binary
      entry = {};
    }
  }
  disk_->store(key, entry);  // a failed write only costs the next process a compile
}

}  // namespace tpps::gl

#pragma once
// GL *driver*: compiles (and caches) programs, draws a RenderPlan in tiles into float
// targets and reads them back. Lives on the thread that owns the platform's context.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "renderer/frame.h"
#include "renderer/gl/gl_api.h"
#include "renderer/gl/platform.h"
#include "renderer/gl/program_cache.h"
#include "renderer/render_plan.h"

namespace tpps::gl {

/// Thrown when a draw stops between tiles because it was cancelled or ran past its deadline.
class DrawCancelled : public std::runtime_error {
 public:
  explicit DrawCancelled(bool deadline)
      : std::runtime_error(deadline ? "render passed its deadline" : "render cancelled"),
        deadline_(deadline) {}
  bool deadline() const { return deadline_; }

 private:
  bool deadline_;
};

/// Why a draw may stop early: a flag someone else sets, and/or a deadline.
struct StopToken {
  const std::atomic<bool>* cancel = nullptr;
  std::optional<std::chrono::steady_clock::time_point> deadline;
};

class Driver {
 public:
  /// Takes ownership of a current context (created on this thread). `program_cache_dir`:
  /// the persistent program cache (program_cache.h); empty: programs are only kept in memory.
  explicit Driver(std::unique_ptr<Platform> platform, const std::string& program_cache_dir = {});
  ~Driver();
  Driver(const Driver&) = delete;
  Driver& operator=(const Driver&) = delete;

  /// Draws `plan` and reads back the channels it asks for. Throws DrawCancelled,
  /// tpps::InternalError (GL failures; compile errors quote the generated line).
  Frame draw(const RenderPlan& plan, const StopToken& stop, DrawStats& stats);

  std::string renderer() const { return renderer_; }
  std::string version() const { return version_; }
  const Platform& platform() const { return *platform_; }
  std::size_t cached_programs() const { return programs_.size(); }

 private:
  GLuint program_for(const RenderPlan& plan, DrawStats& stats);
  // The persistent cache's program for `key`, or 0 (absent, bad, or refused by the driver).
  // `validated`: the entry vouches for the sources (also when its binary was refused).
  GLuint program_from_disk(const ProgramKey& key, bool& validated);
  GLuint compile_program(const RenderPlan& plan, bool validated, DrawStats& stats);
  void store_on_disk(const ProgramKey& key, GLuint program);
  void ensure_targets(int width, int height);
  void upload_segments(const RenderPlan& plan);
  void set_uniforms(GLuint program, const RenderPlan& plan);
  void set_footprint(GLuint program, const RenderPlan& plan);  // footprint.vert.glsl's polygon
  void check(const char* what);
  void clear_to_miss(const RenderPlan& plan);  // every target to what a missing segment writes
  std::uint64_t draw_tiles(const RenderPlan& plan, const StopToken& stop);
  std::uint64_t draw_rasterized(const RenderPlan& plan, const StopToken& stop);
  std::uint64_t elapsed_ns(const GLuint* pair);  // waits for the pair's second timestamp

  std::unique_ptr<Platform> platform_;
  GlApi gl_;
  std::string renderer_, version_, vendor_;
  std::optional<DiskProgramCache> disk_;  // absent: no persistent cache
  GLint binary_formats_ = 0;              // GL_NUM_PROGRAM_BINARY_FORMATS
  ContextTimes context_times_;            // reported by the first draw, then zeros
  /// Program cache by source hash, least recently used evicted first (an llvmpipe program
  /// costs ~5.7 MiB of RSS, so the count bound is a memory bound).
  struct CachedProgram {
    GLuint program = 0;
    std::uint64_t last_used = 0;
  };
  std::map<std::uint64_t, CachedProgram> programs_;
  std::uint64_t use_clock_ = 0;
  GLuint vao_ = 0, fbo_ = 0;
  GLuint queries_[4] = {};  // two timestamp pairs: two tiles in flight
  static constexpr int kTargets = 7;
  GLuint targets_[kTargets] = {};
  GLuint depth_target_ = 0;  // 32-bit float depth: the ray parameter t (rasterized methods)
  GLuint segment_textures_[2] = {};
  int target_w_ = 0, target_h_ = 0;
};

}  // namespace tpps::gl

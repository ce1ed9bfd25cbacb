#pragma once
// GL *driver*: compiles (and caches) programs, draws a RenderPlan into float targets (in
// tiles, or in two depth passes for a rasterized method: driver_passes.cpp) and reads them
// back. Lives on the thread that owns the platform's context.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "renderer/image/frame.h"
#include "renderer/gl/gl_api.h"
#include "renderer/gl/platform.h"
#include "renderer/gl/program_cache.h"
#include "renderer/plan/render_plan.h"
#include "renderer/plan/shader_interface.h"
#include "renderer/core/stop_token.h"

namespace tpps::gl {

// DrawCancelled and StopToken live in renderer/core/stop_token.h (planning stops with them too).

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
  // Sizes the targets; a new size drops every target texture (they are made again on use).
  void ensure_targets(int width, int height);
  // Attaches, at each location the plan draws into, a texture of the format its outputs need
  // (made on first use: a PNG draw allocates one 8-bit target, not seven float ones) and
  // sets the draw buffers to exactly those locations.
  void attach_targets(const RenderPlan& plan);
  GLuint target_texture(int location, GLenum internal_format);
  // Reads the plan's outputs into `frame` (rows from the top for images).
  void read_back(const RenderPlan& plan, Frame& frame);
  void upload_segments(const RenderPlan& plan);
  void set_uniforms(GLuint program, const RenderPlan& plan);
  void set_footprint(GLuint program, const RenderPlan& plan);  // footprint.vert.glsl's polygon
  void upload_polygon(const std::vector<float>& ndc);          // one polygon into u_footprint
  GLint footprint_count_loc_ = -1, footprint_loc_ = -1;       // of the program drawing now
  void check(const char* what);
  void clear_to_miss(const RenderPlan& plan);  // every target to what a missing segment writes
  std::uint64_t draw_tiles(const RenderPlan& plan, const StopToken& stop);
  // `programs`: the plan's program, then those of plan.more_programs (uniforms set).
  std::uint64_t draw_rasterized(const RenderPlan& plan, const std::vector<GLuint>& programs, const StopToken& stop);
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
  static constexpr int kTargets = shader::kTargetCount;
  /// Target textures at target_w_ x target_h_ by (location, internal format); location -1 is
  /// the depth-stencil buffer of rasterized methods (32-bit float depth: the ray parameter t;
  /// 8-bit stencil: which solid the entry pass found).
  std::map<std::pair<int, GLenum>, GLuint> textures_;
  GLuint attached_[kTargets + 1] = {};  // texture at each colour location now; [kTargets]: depth-stencil
  bool pack_invert_ = false;   // GL_MESA_pack_invert: glReadPixels can write rows top first
  /// GL_FRAGMENT_SHADER_INVOCATIONS (GL 4.6, ARB_pipeline_statistics_query) counted around each
  /// draw when the driver has it (DrawStats::fragment_invocations).
  GLuint invocations_query_ = 0;
  bool counts_invocations_ = false;
  GLuint segment_textures_[2] = {};
  int target_w_ = 0, target_h_ = 0;
};

}  // namespace tpps::gl

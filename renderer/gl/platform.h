#pragma once
// GL *platform*: creating a headless OpenGL 4.5 core context (EGL device, EGL surfaceless
// or OSMesa) and resolving GL entry points for it. Drawing lives in the driver, not here.
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "renderer/image/frame.h"

namespace tpps::gl {

/// Which context-creation path to use. Auto tries EglDevice (hardware device first,
/// then the software one), then EglSurfaceless, then OSMesa.
enum class BackendKind { Auto, EglDevice, EglSurfaceless, OSMesa };

/// "auto" | "egl-device" | "egl-surfaceless" | "osmesa"; throws tpps::UserError otherwise.
BackendKind parse_backend_kind(std::string_view name);
std::string to_string(BackendKind kind);

/// What the caller asked for. egl_device < 0 means "choose" (hardware first).
struct PlatformOptions {
  BackendKind kind = BackendKind::Auto;
  int egl_device = -1;
  /// The persistent program cache's directory (program_cache.h); empty: none.
  std::string program_cache_dir{};  // ({} keeps {kind, device} initializers warning-free)
};

/// Options from the environment (TPPS_GL_BACKEND, TPPS_EGL_DEVICE) over `base`;
/// an explicit non-Auto base.kind (a --backend flag) wins over the environment. An empty
/// base.program_cache_dir becomes TPPS_CACHE_DIR / XDG_CACHE_HOME / HOME's (none with
/// TPPS_NO_DISK_CACHE), and Mesa's shader cache is pointed beside it
/// (configure_mesa_shader_cache; call this before the first context).
PlatformOptions platform_options_from_env(PlatformOptions base);

/// A live context. All calls must come from one thread: the thread that created it.
class Platform {
 public:
  virtual ~Platform() = default;
  /// The kind that was actually created (never Auto).
  virtual BackendKind kind() const = 0;
  /// Human-readable detail, e.g. "EGL device 0 of 1 (software: EGL_MESA_device_software)".
  virtual std::string description() const = 0;
  /// Resolves a GL function (core or extension) for this context; nullptr if unknown.
  /// Caveat: GLVND (EGL) and Mesa's glapi (OSMesa) hand out a no-op stub for *any*
  /// gl* name, so non-null does not prove support: check GL_VERSION / extensions.
  virtual void* get_proc_address(const char* name) const = 0;

  /// How long creating this context took (filled by the backend and create_platform).
  ContextTimes times;
};

/// Creates a context and makes it current on the calling thread. Throws
/// tpps::InternalError naming every path tried, why each failed, and how to override
/// (--backend / TPPS_GL_BACKEND / TPPS_EGL_DEVICE).
std::unique_ptr<Platform> create_platform(const PlatformOptions& options);

/// One line per EGL device: index, hardware/software, extensions of note (for `tpps info`).
std::vector<std::string> list_egl_devices();

}  // namespace tpps::gl

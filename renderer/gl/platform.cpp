// Backend names, environment overrides and the fallback order of create_platform().
// The backends themselves live in platform_egl.cpp and platform_osmesa.cpp.
#include "renderer/gl/platform.h"

#include <GL/glcorearb.h>
#ifdef TPPS_SANITIZE_BUILD
#include <dlfcn.h>
#endif

#include <charconv>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <utility>

#include "renderer/core/error.h"
#include "renderer/gl/platform_detail.h"
#include "renderer/gl/program_cache.h"

namespace tpps::gl {
namespace {

constexpr std::pair<BackendKind, std::string_view> kNames[] = {
    {BackendKind::Auto, "auto"},
    {BackendKind::EglDevice, "egl-device"},
    {BackendKind::EglSurfaceless, "egl-surfaceless"},
    {BackendKind::OSMesa, "osmesa"},
};

std::string valid_names() {
  std::string out;
  for (const auto& [kind, name] : kNames) {
    if (!out.empty()) out += ", ";
    out += name;
  }
  return out;
}

/// getenv, with an empty value read as unset.
const char* env_value(const char* name) {
  const char* value = std::getenv(name);
  return value != nullptr && *value != '\0' ? value : nullptr;
}

std::string override_hint() {
  return "Override with --backend or TPPS_GL_BACKEND (" + valid_names() +
         "); pick an EGL device with TPPS_EGL_DEVICE=<index> (`tpps info` lists them).";
}

}  // namespace

BackendKind parse_backend_kind(std::string_view name) {
  for (const auto& [kind, known] : kNames) {
    if (name == known) return kind;
  }
  throw UserError("",
                  "unknown GL backend '" + std::string(name) + "' (valid: " + valid_names() + ")",
                  "invalid_option");
}

std::string to_string(BackendKind kind) {
  for (const auto& [known, name] : kNames) {
    if (kind == known) return std::string(name);
  }
  return "unknown";
}

PlatformOptions platform_options_from_env(PlatformOptions base) {
  if (base.kind == BackendKind::Auto) {
    if (const char* value = env_value("TPPS_GL_BACKEND")) {
      try {
        base.kind = parse_backend_kind(value);
      } catch (const UserError& e) {
        throw UserError("", "TPPS_GL_BACKEND: " + e.message(), e.kind());
      }
    }
  }
  if (base.egl_device < 0) {
    if (const char* value = env_value("TPPS_EGL_DEVICE")) {
      const std::string_view text(value);
      int index = -1;
      const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), index);
      if (ec != std::errc() || end != text.data() + text.size() || index < 0) {
        throw UserError("",
                        "TPPS_EGL_DEVICE: expected a non-negative EGL device index, got '" +
                            std::string(text) + "' (`tpps info` lists the devices)",
                        "invalid_option");
      }
      base.egl_device = index;
    }
  }
  if (base.program_cache_dir.empty()) base.program_cache_dir = program_cache_dir_from_env();
  configure_mesa_shader_cache();
  return base;
}

#ifdef TPPS_SANITIZE_BUILD
// Sanitizer builds only: LeakSanitizer reports at exit, after Mesa has unloaded its driver,
// so frames inside the driver point at whatever is mapped there later and cannot be named
// or suppressed (tests/sanitizer/lsan.supp). Pinning the GL libraries keeps them named.
void pin_gl_libraries() {
  static const bool pinned = [] {
    for (const char* name : {"libEGL_mesa.so.0", "libOSMesa.so.8", "/usr/lib/x86_64-linux-gnu/dri/swrast_dri.so"})
      dlopen(name, RTLD_LAZY | RTLD_NODELETE);  // the handle is kept on purpose
    return true;
  }();
  (void)pinned;
}
#endif

std::unique_ptr<Platform> create_platform(const PlatformOptions& options) {
#ifdef TPPS_SANITIZE_BUILD
  pin_gl_libraries();
#endif
  using Factory = std::unique_ptr<Platform> (*)(int);
  struct Candidate {
    BackendKind kind;
    Factory make;
  };
  static constexpr Candidate kAll[] = {
      {BackendKind::EglDevice,
       [](int device) { return detail::create_egl_device_platform(device); }},
      {BackendKind::EglSurfaceless, [](int) { return detail::create_egl_surfaceless_platform(); }},
      {BackendKind::OSMesa, [](int) { return detail::create_osmesa_platform(); }},
  };

  const auto start = std::chrono::steady_clock::now();
  std::string tried;
  for (const Candidate& candidate : kAll) {
    if (options.kind != BackendKind::Auto && options.kind != candidate.kind) continue;
    try {
      std::unique_ptr<Platform> platform = candidate.make(options.egl_device);
      platform->times.total_ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
      return platform;
    } catch (const detail::AttemptFailed& e) {
      tried += "\n  - " + to_string(candidate.kind) + ": " + e.what();
    }
  }
  throw InternalError("could not create a headless OpenGL 4.5 core context (backend " +
                      to_string(options.kind) + "). Tried:" + tried + "\n" + override_hint());
}

std::vector<std::string> list_egl_devices() { return detail::describe_egl_devices(); }

namespace detail {

bool has_extension(const char* list, std::string_view ext) {
  if (list == nullptr || ext.empty()) return false;
  std::string_view rest(list);
  while (!rest.empty()) {
    const auto space = rest.find(' ');
    if (rest.substr(0, space) == ext) return true;
    if (space == std::string_view::npos) break;
    rest.remove_prefix(space + 1);
  }
  return false;
}

GlStrings check_gl_context(const Platform& platform) {
  auto get_string = reinterpret_cast<PFNGLGETSTRINGPROC>(platform.get_proc_address("glGetString"));
  if (get_string == nullptr) throw AttemptFailed("glGetString could not be resolved");
  auto read = [&](GLenum name) {
    const auto* text = reinterpret_cast<const char*>(get_string(name));
    return text != nullptr ? std::string(text) : std::string();
  };
  GlStrings strings{read(GL_VENDOR), read(GL_RENDERER), read(GL_VERSION)};
  if (strings.version.empty()) {
    throw AttemptFailed("glGetString(GL_VERSION) returned nothing (context not current?)");
  }
  int major = 0, minor = 0;
  if (std::sscanf(strings.version.c_str(), "%d.%d", &major, &minor) != 2 ||
      major * 100 + minor < 405) {
    throw AttemptFailed("context reports GL_VERSION '" + strings.version +
                        "', OpenGL 4.5 core is required");
  }
  return strings;
}

}  // namespace detail
}  // namespace tpps::gl

#pragma once
// Private to the platform files: the per-backend factories that create_platform() tries in
// turn, and the small helpers they share. Not part of the public interface (platform.h).
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "renderer/gl/platform.h"

namespace tpps::gl::detail {

/// One backend could not be created; create_platform() records the reason and moves on to
/// the next candidate. Anything else thrown by a factory (tpps::InternalError for a bad
/// explicit device index) is not a fallback case and propagates as is.
class AttemptFailed : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// EGL device platform. requested_index < 0: hardware devices first, then software ones;
/// otherwise exactly that device (tpps::InternalError if it does not exist).
std::unique_ptr<Platform> create_egl_device_platform(int requested_index);
/// EGL platform EGL_PLATFORM_SURFACELESS_MESA on the default display.
std::unique_ptr<Platform> create_egl_surfaceless_platform();
/// OSMesa, loaded with dlopen at first use (never linked).
std::unique_ptr<Platform> create_osmesa_platform();
/// Backs list_egl_devices().
std::vector<std::string> describe_egl_devices();

/// What the current context reports about itself.
struct GlStrings {
  std::string vendor, renderer, version;
};
/// Reads GL_VENDOR / GL_RENDERER / GL_VERSION through platform.get_proc_address (the context
/// must be current) and checks the version is at least 4.5; throws AttemptFailed otherwise.
GlStrings check_gl_context(const Platform& platform);

/// True when `ext` is one of the space-separated names in `list` (null-safe).
bool has_extension(const char* list, std::string_view ext);

}  // namespace tpps::gl::detail

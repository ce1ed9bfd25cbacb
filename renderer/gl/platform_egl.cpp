// EGL platforms: a device display (EGL_EXT_platform_device, hardware devices preferred) or
// Mesa's surfaceless display. Both create an OpenGL 4.5 core context without a config
// (EGL_KHR_no_config_context) and make it current without a surface
// (EGL_KHR_surfaceless_context); all drawing then goes into FBOs.
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "renderer/core/error.h"
#include "renderer/gl/platform_detail.h"

namespace tpps::gl::detail {
namespace {

std::string egl_error_name(EGLint code) {
  switch (code) {
#define TPPS_EGL_ERROR(name) \
  case name:                 \
    return #name;
    TPPS_EGL_ERROR(EGL_SUCCESS)
    TPPS_EGL_ERROR(EGL_NOT_INITIALIZED)
    TPPS_EGL_ERROR(EGL_BAD_ACCESS)
    TPPS_EGL_ERROR(EGL_BAD_ALLOC)
    TPPS_EGL_ERROR(EGL_BAD_ATTRIBUTE)
    TPPS_EGL_ERROR(EGL_BAD_CONFIG)
    TPPS_EGL_ERROR(EGL_BAD_CONTEXT)
    TPPS_EGL_ERROR(EGL_BAD_CURRENT_SURFACE)
    TPPS_EGL_ERROR(EGL_BAD_DISPLAY)
    TPPS_EGL_ERROR(EGL_BAD_MATCH)
    TPPS_EGL_ERROR(EGL_BAD_NATIVE_PIXMAP)
    TPPS_EGL_ERROR(EGL_BAD_NATIVE_WINDOW)
    TPPS_EGL_ERROR(EGL_BAD_PARAMETER)
    TPPS_EGL_ERROR(EGL_BAD_SURFACE)
    TPPS_EGL_ERROR(EGL_CONTEXT_LOST)
    TPPS_EGL_ERROR(EGL_BAD_DEVICE_EXT)
#undef TPPS_EGL_ERROR
    default: {
      char hex[16];
      std::snprintf(hex, sizeof hex, "0x%04X", static_cast<unsigned>(code));
      return std::string("EGL error ") + hex;
    }
  }
}

using Clock = std::chrono::steady_clock;
/// Milliseconds since `start`, and restarts it (one step of ContextTimes).
double lap(Clock::time_point& start) {
  const Clock::time_point now = Clock::now();
  const double ms = std::chrono::duration<double, std::milli>(now - start).count();
  start = now;
  return ms;
}

/// "<what> failed: EGL_BAD_MATCH"; reads (and clears) the thread's EGL error.
AttemptFailed egl_failure(const std::string& what) {
  return AttemptFailed(what + " failed: " + egl_error_name(eglGetError()));
}

/// Client-extension entry points, resolved once per process (null where unsupported).
struct EglClientExtensions {
  PFNEGLQUERYDEVICESEXTPROC query_devices = nullptr;
  PFNEGLQUERYDEVICESTRINGEXTPROC query_device_string = nullptr;
  PFNEGLGETPLATFORMDISPLAYEXTPROC get_platform_display = nullptr;
  bool platform_device = false, platform_surfaceless = false;
};

const EglClientExtensions& client_extensions() {
  static const EglClientExtensions ext = [] {
    EglClientExtensions e;
    // Null (EGL_BAD_DISPLAY) when EGL_EXT_client_extensions is missing: then nothing applies.
    const char* list = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (list == nullptr) {
      eglGetError();
      return e;
    }
    if (has_extension(list, "EGL_EXT_platform_base")) {
      e.get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
          eglGetProcAddress("eglGetPlatformDisplayEXT"));
    }
    if (has_extension(list, "EGL_EXT_device_enumeration") ||
        has_extension(list, "EGL_EXT_device_base")) {
      e.query_devices =
          reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
    }
    if (has_extension(list, "EGL_EXT_device_query") || has_extension(list, "EGL_EXT_device_base")) {
      e.query_device_string = reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(
          eglGetProcAddress("eglQueryDeviceStringEXT"));
    }
    e.platform_device =
        e.get_platform_display != nullptr && has_extension(list, "EGL_EXT_platform_device");
    e.platform_surfaceless =
        e.get_platform_display != nullptr && has_extension(list, "EGL_MESA_platform_surfaceless");
    return e;
  }();
  return ext;
}

// --- Display ownership --------------------------------------------------------------
// EGLDisplays are process-wide singletons per (platform, native display): two Platforms on
// the same device share one, and eglTerminate would pull it from under the other. So count
// our references and terminate on the last one, and only if we were the ones to
// initialize it (a display someone else in the process had initialized is left alone).
struct DisplayUse {
  int refs = 0;
  bool owned = false;
};
struct DisplayRegistry {
  std::mutex mutex;
  std::map<EGLDisplay, DisplayUse> uses;
};
/// Never destroyed, so a Platform released during static destruction still finds it.
DisplayRegistry& displays() {
  static auto* registry = new DisplayRegistry;
  return *registry;
}

/// Initializes (or re-uses) `display`; returns the EGL version. Throws AttemptFailed.
std::pair<EGLint, EGLint> acquire_display(EGLDisplay display) {
  DisplayRegistry& registry = displays();
  std::lock_guard lock(registry.mutex);
  DisplayUse& use = registry.uses[display];
  if (use.refs == 0) {
    // eglQueryString succeeds only on an initialized display.
    use.owned = eglQueryString(display, EGL_VERSION) == nullptr;
    eglGetError();
  }
  EGLint major = 0, minor = 0;
  if (eglInitialize(display, &major, &minor) != EGL_TRUE) {
    AttemptFailed failure = egl_failure("eglInitialize");
    if (use.refs == 0) registry.uses.erase(display);
    throw failure;
  }
  ++use.refs;
  return {major, minor};
}

void release_display(EGLDisplay display) {
  DisplayRegistry& registry = displays();
  std::lock_guard lock(registry.mutex);
  auto it = registry.uses.find(display);
  if (it == registry.uses.end() || --it->second.refs > 0) return;
  if (it->second.owned) eglTerminate(display);
  registry.uses.erase(it);
}

// --- The platform -------------------------------------------------------------------
class EglPlatform final : public Platform {
 public:
  explicit EglPlatform(BackendKind kind) : kind_(kind) {}
  EglPlatform(const EglPlatform&) = delete;
  EglPlatform& operator=(const EglPlatform&) = delete;

  ~EglPlatform() override {
    if (display_ == EGL_NO_DISPLAY) return;
    if (context_ != EGL_NO_CONTEXT) {
      eglBindAPI(EGL_OPENGL_API);  // eglGetCurrentContext answers for the bound API
      if (eglGetCurrentContext() == context_) {
        eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      }
      eglDestroyContext(display_, context_);
    }
    release_display(display_);
  }

  /// Initializes the display, creates the 4.5 core context and makes it current.
  /// `started`: when finding the display began (ContextTimes::display_ms).
  void open(EGLDisplay display, const std::string& label, Clock::time_point started) {
    if (display == EGL_NO_DISPLAY) throw egl_failure("eglGetPlatformDisplayEXT");
    times.display_ms = lap(started);
    const auto [major, minor] = acquire_display(display);
    times.initialize_ms = lap(started);
    display_ = display;
    const char* exts = eglQueryString(display_, EGL_EXTENSIONS);
    if (major == 1 && minor < 5 && !has_extension(exts, "EGL_KHR_create_context")) {
      throw AttemptFailed("EGL " + std::to_string(major) + "." + std::to_string(minor) +
                          " without EGL_KHR_create_context cannot request a 4.5 core context");
    }
    if (!has_extension(exts, "EGL_KHR_surfaceless_context")) {
      throw AttemptFailed("display lacks EGL_KHR_surfaceless_context");
    }
    if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) throw egl_failure("eglBindAPI(EGL_OPENGL_API)");

    EGLConfig config = EGL_NO_CONFIG_KHR;
    if (!has_extension(exts, "EGL_KHR_no_config_context") &&
        !has_extension(exts, "EGL_MESA_configless_context")) {
      const EGLint wanted[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE, EGL_DONT_CARE,
                               EGL_NONE};
      EGLint count = 0;
      if (eglChooseConfig(display_, wanted, &config, 1, &count) != EGL_TRUE || count < 1) {
        throw AttemptFailed("no EGL_KHR_no_config_context and no config with EGL_OPENGL_BIT");
      }
    }
    const EGLint attribs[] = {EGL_CONTEXT_MAJOR_VERSION_KHR,
                              4,
                              EGL_CONTEXT_MINOR_VERSION_KHR,
                              5,
                              EGL_CONTEXT_OPENGL_PROFILE_MASK_KHR,
                              EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT_KHR,
                              EGL_NONE};
    context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, attribs);
    if (context_ == EGL_NO_CONTEXT) throw egl_failure("eglCreateContext(OpenGL 4.5 core)");
    times.create_ms = lap(started);
    if (eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_) != EGL_TRUE) {
      throw egl_failure("eglMakeCurrent(EGL_NO_SURFACE)");
    }
    const GlStrings gl = check_gl_context(*this);
    times.make_current_ms = lap(started);
    const char* vendor = eglQueryString(display_, EGL_VENDOR);
    description_ = label + ", EGL " + std::to_string(major) + "." + std::to_string(minor) +
                   (vendor != nullptr ? std::string(" ") + vendor : std::string()) +
                   "; GL_RENDERER " + gl.renderer + "; GL_VERSION " + gl.version;
  }

  BackendKind kind() const override { return kind_; }
  std::string description() const override { return description_; }
  void* get_proc_address(const char* name) const override {
    // With GLVND this resolves core GL entry points too (EGL_KHR_get_all_proc_addresses).
    return reinterpret_cast<void*>(eglGetProcAddress(name));
  }

 private:
  BackendKind kind_;
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
  std::string description_;
};

// --- Devices ------------------------------------------------------------------------
struct DeviceInfo {
  EGLDeviceEXT handle = nullptr;
  bool software = false;
  std::string extensions, detail;  // detail: "EGL_MESA_device_software" or name / node
};

std::string device_string(EGLDeviceEXT device, EGLint name) {
  const char* text = client_extensions().query_device_string(device, name);
  if (text == nullptr) eglGetError();
  return text != nullptr ? text : "";
}

/// All devices eglQueryDevicesEXT reports, in its order. Throws AttemptFailed.
std::vector<DeviceInfo> query_devices() {
  const EglClientExtensions& ext = client_extensions();
  if (ext.query_devices == nullptr || ext.query_device_string == nullptr) {
    throw AttemptFailed("EGL has no device enumeration (EGL_EXT_device_enumeration/_query)");
  }
  EGLint count = 0;
  if (ext.query_devices(0, nullptr, &count) != EGL_TRUE) throw egl_failure("eglQueryDevicesEXT");
  std::vector<EGLDeviceEXT> handles(static_cast<size_t>(count));
  if (count > 0 && ext.query_devices(count, handles.data(), &count) != EGL_TRUE) {
    throw egl_failure("eglQueryDevicesEXT");
  }
  handles.resize(static_cast<size_t>(count));

  std::vector<DeviceInfo> devices;
  for (EGLDeviceEXT handle : handles) {
    DeviceInfo info;
    info.handle = handle;
    info.extensions = device_string(handle, EGL_EXTENSIONS);
    const char* exts = info.extensions.c_str();
    info.software = has_extension(exts, "EGL_MESA_device_software");
    std::vector<std::string> parts;
    if (info.software) parts.emplace_back("EGL_MESA_device_software");
    if (has_extension(exts, "EGL_EXT_device_query_name")) {
      std::string name = device_string(handle, EGL_VENDOR);
      const std::string renderer = device_string(handle, EGL_RENDERER_EXT);
      if (!renderer.empty()) name += (name.empty() ? "" : " ") + renderer;
      if (!name.empty()) parts.push_back(name);
    }
    std::string node;
    if (has_extension(exts, "EGL_EXT_device_drm_render_node")) {
      node = device_string(handle, EGL_DRM_RENDER_NODE_FILE_EXT);
    }
    if (node.empty() && has_extension(exts, "EGL_EXT_device_drm")) {
      node = device_string(handle, EGL_DRM_DEVICE_FILE_EXT);
    }
    if (!node.empty()) parts.push_back(node);
    for (const std::string& part : parts) info.detail += (info.detail.empty() ? "" : ", ") + part;
    devices.push_back(std::move(info));
  }
  return devices;
}

std::string device_label(const DeviceInfo& device) {
  return std::string(device.software ? "software" : "hardware") +
         (device.detail.empty() ? "" : ": " + device.detail);
}

}  // namespace

std::vector<std::string> describe_egl_devices() {
  std::vector<std::string> lines;
  std::vector<DeviceInfo> devices;
  try {
    devices = query_devices();
  } catch (const AttemptFailed&) {
    return lines;
  }
  for (size_t i = 0; i < devices.size(); ++i) {
    lines.push_back(std::to_string(i) + ": " + device_label(devices[i]) +
                    " (extensions: " + devices[i].extensions + ")");
  }
  return lines;
}

std::unique_ptr<Platform> create_egl_device_platform(int requested_index) {
  Clock::time_point started = Clock::now();
  const EglClientExtensions& ext = client_extensions();
  if (!ext.platform_device) throw AttemptFailed("EGL lacks EGL_EXT_platform_device");
  const std::vector<DeviceInfo> devices = query_devices();
  const int count = static_cast<int>(devices.size());

  std::vector<int> order;
  if (requested_index >= 0) {
    if (requested_index >= count) {
      std::string listing;
      for (int i = 0; i < count; ++i) {
        listing += "; " + std::to_string(i) + ": " + device_label(devices[static_cast<size_t>(i)]);
      }
      throw InternalError(
          "EGL device index " + std::to_string(requested_index) +
          " was requested (TPPS_EGL_DEVICE) but " + std::to_string(count) + " EGL device" +
          (count == 1 ? "" : "s") + " exist" + (count == 1 ? "s" : "") +
          (count > 0 ? " (valid indices 0.." + std::to_string(count - 1) + ")" : "") + listing +
          ". Unset TPPS_EGL_DEVICE or pick an index from `tpps info`.");
    }
    order.push_back(requested_index);
  } else {
    for (int pass = 0; pass < 2; ++pass) {  // hardware first, then software
      for (int i = 0; i < count; ++i) {
        if (devices[static_cast<size_t>(i)].software == (pass == 1)) order.push_back(i);
      }
    }
  }
  if (order.empty()) throw AttemptFailed("eglQueryDevicesEXT found no devices");

  std::string failures;
  for (int index : order) {
    const DeviceInfo& device = devices[static_cast<size_t>(index)];
    const std::string label = "EGL device " + std::to_string(index) + " of " +
                              std::to_string(count) + " (" + device_label(device) + ")";
    auto platform = std::make_unique<EglPlatform>(BackendKind::EglDevice);
    try {
      platform->open(ext.get_platform_display(EGL_PLATFORM_DEVICE_EXT, device.handle, nullptr),
                     label, started);
      return platform;
    } catch (const AttemptFailed& e) {
      failures += (failures.empty() ? "" : "; ") + label + ": " + e.what();
    }
  }
  throw AttemptFailed(failures);
}

std::unique_ptr<Platform> create_egl_surfaceless_platform() {
  const Clock::time_point started = Clock::now();
  const EglClientExtensions& ext = client_extensions();
  if (!ext.platform_surfaceless) throw AttemptFailed("EGL lacks EGL_MESA_platform_surfaceless");
  auto platform = std::make_unique<EglPlatform>(BackendKind::EglSurfaceless);
  platform->open(
      ext.get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr),
      "EGL surfaceless (EGL_MESA_platform_surfaceless)", started);
  return platform;
}

}  // namespace tpps::gl::detail

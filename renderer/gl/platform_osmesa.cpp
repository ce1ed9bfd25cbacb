// OSMesa platform: Mesa's off-screen software context, the last fallback.
// libOSMesa exports the same gl* symbols as libOpenGL, so it is never linked: it is loaded
// with dlopen(RTLD_LOCAL) and every GL call goes through OSMesaGetProcAddress.
#include <dlfcn.h>

#include <array>
#include <mutex>
#include <string>
#include <type_traits>
#include <utility>

#include "renderer/gl/platform_detail.h"

#if defined(TPPS_HAVE_OSMESA_HEADER) && TPPS_HAVE_OSMESA_HEADER
#include <GL/osmesa.h>  // only to check the declarations below against the real ones
#endif

struct osmesa_context;  // opaque, as in <GL/osmesa.h>

namespace tpps::gl::detail {
namespace {

// The few <GL/osmesa.h> constants used here (stable since Mesa 11).
constexpr int kOsmesaFormat = 0x22;
constexpr int kOsmesaRgba = 0x1908;  // GL_RGBA
constexpr int kOsmesaDepthBits = 0x30;
constexpr int kOsmesaStencilBits = 0x31;
constexpr int kOsmesaAccumBits = 0x32;
constexpr int kOsmesaProfile = 0x33;
constexpr int kOsmesaCoreProfile = 0x34;
constexpr int kOsmesaContextMajorVersion = 0x36;
constexpr int kOsmesaContextMinorVersion = 0x37;
constexpr unsigned kGlUnsignedByte = 0x1401;

using Context = osmesa_context*;
using Proc = void (*)();
using CreateContextAttribsFn = Context (*)(const int*, Context);
using MakeCurrentFn = unsigned char (*)(Context, void*, unsigned, int, int);
using DestroyContextFn = void (*)(Context);
using GetCurrentContextFn = Context (*)();
using GetProcAddressFn = Proc (*)(const char*);

#if defined(TPPS_HAVE_OSMESA_HEADER) && TPPS_HAVE_OSMESA_HEADER
static_assert(kOsmesaFormat == OSMESA_FORMAT && kOsmesaRgba == OSMESA_RGBA &&
              kOsmesaDepthBits == OSMESA_DEPTH_BITS && kOsmesaStencilBits == OSMESA_STENCIL_BITS &&
              kOsmesaAccumBits == OSMESA_ACCUM_BITS && kOsmesaProfile == OSMESA_PROFILE &&
              kOsmesaCoreProfile == OSMESA_CORE_PROFILE &&
              kOsmesaContextMajorVersion == OSMESA_CONTEXT_MAJOR_VERSION &&
              kOsmesaContextMinorVersion == OSMESA_CONTEXT_MINOR_VERSION &&
              kGlUnsignedByte == GL_UNSIGNED_BYTE);
static_assert(std::is_same_v<decltype(&::OSMesaCreateContextAttribs), CreateContextAttribsFn>);
static_assert(std::is_same_v<decltype(&::OSMesaMakeCurrent), MakeCurrentFn>);
static_assert(std::is_same_v<decltype(&::OSMesaDestroyContext), DestroyContextFn>);
static_assert(std::is_same_v<decltype(&::OSMesaGetCurrentContext), GetCurrentContextFn>);
static_assert(std::is_same_v<decltype(&::OSMesaGetProcAddress), GetProcAddressFn>);
#endif

/// The entry points of the loaded library.
struct OSMesaApi {
  std::string library;
  CreateContextAttribsFn create_context_attribs = nullptr;
  MakeCurrentFn make_current = nullptr;
  DestroyContextFn destroy_context = nullptr;
  GetCurrentContextFn get_current_context = nullptr;
  GetProcAddressFn get_proc_address = nullptr;
};

template <class Fn>
bool resolve(void* handle, const char* name, Fn& out, std::string& missing) {
  out = reinterpret_cast<Fn>(dlsym(handle, name));
  if (out == nullptr) missing += std::string(missing.empty() ? "" : ", ") + name;
  return out != nullptr;
}

/// Loads libOSMesa once per process and keeps it loaded: it carries LLVM and its own
/// globals, and unloading such a library while anything may still refer to it is not safe.
/// A failed load is retried on the next call. Throws AttemptFailed.
const OSMesaApi& load_osmesa() {
  static std::mutex mutex;
  static const OSMesaApi* loaded = nullptr;  // never freed: platforms may outlive statics
  std::lock_guard lock(mutex);
  if (loaded != nullptr) return *loaded;

  std::string errors;
  for (const char* name : {"libOSMesa.so.8", "libOSMesa.so"}) {
    void* handle = dlopen(name, RTLD_LOCAL | RTLD_NOW);
    if (handle == nullptr) {
      const char* why = dlerror();
      errors += std::string(errors.empty() ? "" : "; ") + (why != nullptr ? why : name);
      continue;
    }
    OSMesaApi api;
    api.library = name;
    std::string missing;
    resolve(handle, "OSMesaCreateContextAttribs", api.create_context_attribs, missing);
    resolve(handle, "OSMesaMakeCurrent", api.make_current, missing);
    resolve(handle, "OSMesaDestroyContext", api.destroy_context, missing);
    resolve(handle, "OSMesaGetCurrentContext", api.get_current_context, missing);
    resolve(handle, "OSMesaGetProcAddress", api.get_proc_address, missing);
    if (!missing.empty()) {
      // Left loaded on purpose (see above); it is simply not used.
      errors += std::string(errors.empty() ? "" : "; ") + name + " lacks " + missing;
      continue;
    }
    loaded = new OSMesaApi(std::move(api));
    return *loaded;
  }
  throw AttemptFailed("could not load OSMesa: " + errors);
}

class OSMesaPlatform final : public Platform {
 public:
  explicit OSMesaPlatform(const OSMesaApi& api) : api_(api) {}
  OSMesaPlatform(const OSMesaPlatform&) = delete;
  OSMesaPlatform& operator=(const OSMesaPlatform&) = delete;

  ~OSMesaPlatform() override {
    if (context_ == nullptr) return;
    if (api_.get_current_context() == context_) api_.make_current(nullptr, nullptr, 0, 0, 0);
    api_.destroy_context(context_);
  }

  /// Creates the 4.5 core context and makes it current on a 1x1 client buffer.
  void open() {
    const int attribs[] = {kOsmesaFormat,      kOsmesaRgba,
                           kOsmesaDepthBits,   0,  // drawing goes to FBOs; the default
                           kOsmesaStencilBits, 0,  // framebuffer only exists because
                           kOsmesaAccumBits,   0,  // OSMesaMakeCurrent insists on one
                           kOsmesaProfile,     kOsmesaCoreProfile,
                           kOsmesaContextMajorVersion, 4,
                           kOsmesaContextMinorVersion, 5,
                           0};
    context_ = api_.create_context_attribs(attribs, nullptr);
    if (context_ == nullptr) {
      throw AttemptFailed("OSMesaCreateContextAttribs(OpenGL 4.5 core) returned no context");
    }
    if (!api_.make_current(context_, buffer_.data(), kGlUnsignedByte, 1, 1)) {
      throw AttemptFailed("OSMesaMakeCurrent failed");
    }
    const GlStrings gl = check_gl_context(*this);
    description_ = "OSMesa (" + api_.library + "); GL_RENDERER " + gl.renderer +
                   "; GL_VERSION " + gl.version;
  }

  BackendKind kind() const override { return BackendKind::OSMesa; }
  std::string description() const override { return description_; }
  void* get_proc_address(const char* name) const override {
    return reinterpret_cast<void*>(api_.get_proc_address(name));
  }

 private:
  const OSMesaApi& api_;  // lives as long as the process
  Context context_ = nullptr;
  alignas(4) std::array<unsigned char, 4> buffer_{};  // the 1x1 RGBA8 client buffer
  std::string description_;
};

}  // namespace

std::unique_ptr<Platform> create_osmesa_platform() {
  auto platform = std::make_unique<OSMesaPlatform>(load_osmesa());
  platform->open();
  return platform;
}

}  // namespace tpps::gl::detail

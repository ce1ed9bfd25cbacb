// Headless GL platforms: every backend creates a 4.5 core context, resolves GL through its
// own get_proc_address and really draws; names, environment overrides and errors.
#include <GL/glcorearb.h>  // typedefs only: no GL_GLEXT_PROTOTYPES, nothing is linked

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "renderer/core/error.h"
#include "renderer/gl/platform.h"

namespace tpps::gl {
namespace {

/// Sets (or unsets, for nullptr) an environment variable for one scope.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value != nullptr) {
      setenv(name, value, 1);
    } else {
      unsetenv(name);
    }
  }
  ~ScopedEnv() {
    if (old_) {
      setenv(name_, old_->c_str(), 1);
    } else {
      unsetenv(name_);
    }
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  std::optional<std::string> old_;
};

template <class Fn>
Fn resolve(const Platform& platform, const char* name) {
  void* address = platform.get_proc_address(name);
  EXPECT_NE(address, nullptr) << name;
  return reinterpret_cast<Fn>(address);
}

std::string gl_string(const Platform& platform, GLenum name) {
  auto get_string = resolve<PFNGLGETSTRINGPROC>(platform, "glGetString");
  if (get_string == nullptr) return "";
  const auto* text = reinterpret_cast<const char*>(get_string(name));
  return text != nullptr ? text : "";
}

/// Clears a 4x4 RGBA32F texture FBO to a colour outside [0,1] and reads it back.
void expect_float_clear_round_trips(const Platform& platform) {
  auto gen_textures = resolve<PFNGLGENTEXTURESPROC>(platform, "glGenTextures");
  auto bind_texture = resolve<PFNGLBINDTEXTUREPROC>(platform, "glBindTexture");
  auto tex_storage = resolve<PFNGLTEXSTORAGE2DPROC>(platform, "glTexStorage2D");
  auto delete_textures = resolve<PFNGLDELETETEXTURESPROC>(platform, "glDeleteTextures");
  auto gen_framebuffers = resolve<PFNGLGENFRAMEBUFFERSPROC>(platform, "glGenFramebuffers");
  auto bind_framebuffer = resolve<PFNGLBINDFRAMEBUFFERPROC>(platform, "glBindFramebuffer");
  auto framebuffer_texture =
      resolve<PFNGLFRAMEBUFFERTEXTURE2DPROC>(platform, "glFramebufferTexture2D");
  auto check_status =
      resolve<PFNGLCHECKFRAMEBUFFERSTATUSPROC>(platform, "glCheckFramebufferStatus");
  auto delete_framebuffers = resolve<PFNGLDELETEFRAMEBUFFERSPROC>(platform, "glDeleteFramebuffers");
  auto viewport = resolve<PFNGLVIEWPORTPROC>(platform, "glViewport");
  auto clear_color = resolve<PFNGLCLEARCOLORPROC>(platform, "glClearColor");
  auto clear = resolve<PFNGLCLEARPROC>(platform, "glClear");
  auto pixel_store = resolve<PFNGLPIXELSTOREIPROC>(platform, "glPixelStorei");
  auto read_pixels = resolve<PFNGLREADPIXELSPROC>(platform, "glReadPixels");
  auto get_error = resolve<PFNGLGETERRORPROC>(platform, "glGetError");
  ASSERT_FALSE(testing::Test::HasFailure());

  GLuint texture = 0, framebuffer = 0;
  gen_textures(1, &texture);
  bind_texture(GL_TEXTURE_2D, texture);
  tex_storage(GL_TEXTURE_2D, 1, GL_RGBA32F, 4, 4);
  gen_framebuffers(1, &framebuffer);
  bind_framebuffer(GL_FRAMEBUFFER, framebuffer);
  framebuffer_texture(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, texture, 0);
  ASSERT_EQ(check_status(GL_FRAMEBUFFER), static_cast<GLenum>(GL_FRAMEBUFFER_COMPLETE));

  viewport(0, 0, 4, 4);
  clear_color(0.25f, -0.5f, 1.5f, 3.0f);  // float targets are not clamped
  clear(GL_COLOR_BUFFER_BIT);
  std::array<float, 4 * 4 * 4> pixels{};
  pixels.fill(-99.0f);
  pixel_store(GL_PACK_ALIGNMENT, 1);
  read_pixels(0, 0, 4, 4, GL_RGBA, GL_FLOAT, pixels.data());
  EXPECT_EQ(get_error(), static_cast<GLenum>(GL_NO_ERROR));
  for (size_t i = 0; i < pixels.size(); i += 4) {
    EXPECT_EQ(pixels[i + 0], 0.25f) << "pixel " << i / 4;
    EXPECT_EQ(pixels[i + 1], -0.5f) << "pixel " << i / 4;
    EXPECT_EQ(pixels[i + 2], 1.5f) << "pixel " << i / 4;
    EXPECT_EQ(pixels[i + 3], 3.0f) << "pixel " << i / 4;
  }

  bind_framebuffer(GL_FRAMEBUFFER, 0);
  delete_framebuffers(1, &framebuffer);
  delete_textures(1, &texture);
  EXPECT_EQ(get_error(), static_cast<GLenum>(GL_NO_ERROR));
}

class GlPlatformBackend : public testing::TestWithParam<BackendKind> {};

TEST_P(GlPlatformBackend, CreatesA45CoreContextAndDraws) {
  const BackendKind kind = GetParam();
  std::unique_ptr<Platform> platform = create_platform({kind, -1});
  ASSERT_NE(platform, nullptr);
  EXPECT_EQ(platform->kind(), kind);
  const std::string description = platform->description();
  switch (kind) {
    case BackendKind::EglDevice:
      EXPECT_NE(description.find("EGL device"), std::string::npos);
      break;
    case BackendKind::EglSurfaceless:
      EXPECT_NE(description.find("surfaceless"), std::string::npos);
      break;
    default: EXPECT_NE(description.find("OSMesa"), std::string::npos); break;
  }

  const std::string version = gl_string(*platform, GL_VERSION);
  const std::string renderer = gl_string(*platform, GL_RENDERER);
  std::cout << "[ " << to_string(kind) << " ] " << description << "\n"
            << "    GL_RENDERER: " << renderer << "\n    GL_VERSION: " << version << "\n";
  int major = 0, minor = 0;
  ASSERT_EQ(std::sscanf(version.c_str(), "%d.%d", &major, &minor), 2) << version;
  EXPECT_GE(major * 100 + minor, 405) << version;
  EXPECT_FALSE(renderer.empty());
  EXPECT_NE(description.find(renderer), std::string::npos) << description;

  expect_float_clear_round_trips(*platform);
}

INSTANTIATE_TEST_SUITE_P(AllBackends, GlPlatformBackend,
                         testing::Values(BackendKind::EglDevice, BackendKind::EglSurfaceless,
                                         BackendKind::OSMesa),
                         [](const testing::TestParamInfo<BackendKind>& param) {
                           std::string name = to_string(param.param);
                           for (char& c : name) {
                             if (c == '-') c = '_';
                           }
                           return name;
                         });

TEST(GlPlatform, AutoPicksTheEglDeviceHere) {
  std::unique_ptr<Platform> platform = create_platform({});
  EXPECT_EQ(platform->kind(), BackendKind::EglDevice);
}

TEST(GlPlatform, BackendsFollowEachOtherInOneProcess) {
  // EGL (via GLVND) and OSMesa share Mesa's libglapi; each must leave the thread clean.
  for (BackendKind kind : {BackendKind::EglDevice, BackendKind::OSMesa,
                           BackendKind::EglSurfaceless, BackendKind::OSMesa,
                           BackendKind::EglDevice}) {
    SCOPED_TRACE(to_string(kind));
    std::unique_ptr<Platform> platform = create_platform({kind, -1});
    expect_float_clear_round_trips(*platform);
  }
}

TEST(GlPlatform, TwoContextsShareOneDeviceDisplay) {
  std::unique_ptr<Platform> first = create_platform({BackendKind::EglDevice, -1});
  std::unique_ptr<Platform> second = create_platform({BackendKind::EglDevice, -1});  // current
  first.reset();  // must not terminate the display `second` still uses
  expect_float_clear_round_trips(*second);
}

TEST(GlPlatform, ContextsLiveOnSeveralThreadsAtOnce) {
  // One platform per thread, as the backend uses them; creation and teardown overlap.
  std::vector<std::thread> threads;
  for (BackendKind kind : {BackendKind::EglDevice, BackendKind::EglDevice,
                           BackendKind::EglSurfaceless, BackendKind::OSMesa}) {
    threads.emplace_back([kind] {
      for (int round = 0; round < 3; ++round) {
        std::unique_ptr<Platform> platform = create_platform({kind, -1});
        EXPECT_EQ(platform->kind(), kind);
        expect_float_clear_round_trips(*platform);
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
}

TEST(GlPlatform, NamesRoundTrip) {
  for (BackendKind kind : {BackendKind::Auto, BackendKind::EglDevice,
                           BackendKind::EglSurfaceless, BackendKind::OSMesa}) {
    EXPECT_EQ(parse_backend_kind(to_string(kind)), kind);
  }
  EXPECT_EQ(to_string(BackendKind::EglSurfaceless), "egl-surfaceless");
}

TEST(GlPlatform, UnknownBackendNameIsAUserErrorListingTheValidNames) {
  try {
    parse_backend_kind("bogus");
    FAIL() << "no exception";
  } catch (const UserError& e) {
    const std::string message = e.what();
    for (const char* name : {"bogus", "auto", "egl-device", "egl-surfaceless", "osmesa"}) {
      EXPECT_NE(message.find(name), std::string::npos) << message;
    }
  }
}

TEST(GlPlatform, EnvironmentSelectsTheBackend) {
  ScopedEnv backend("TPPS_GL_BACKEND", "osmesa");
  ScopedEnv device("TPPS_EGL_DEVICE", nullptr);
  const PlatformOptions options = platform_options_from_env({});
  EXPECT_EQ(options.kind, BackendKind::OSMesa);
  EXPECT_EQ(options.egl_device, -1);
  std::unique_ptr<Platform> platform = create_platform(options);
  EXPECT_EQ(platform->kind(), BackendKind::OSMesa);

  // An explicit --backend wins over the environment.
  EXPECT_EQ(platform_options_from_env({BackendKind::EglSurfaceless, -1}).kind,
            BackendKind::EglSurfaceless);
}

TEST(GlPlatform, BadEnvironmentValuesAreUserErrors) {
  {
    ScopedEnv backend("TPPS_GL_BACKEND", "bogus");
    EXPECT_THROW(platform_options_from_env({}), UserError);
  }
  for (const char* value : {"abc", "-1", "1x", "99999999999"}) {
    ScopedEnv device("TPPS_EGL_DEVICE", value);
    EXPECT_THROW(platform_options_from_env({}), UserError) << value;
  }
  ScopedEnv empty("TPPS_GL_BACKEND", "");  // empty reads as unset
  EXPECT_EQ(platform_options_from_env({}).kind, BackendKind::Auto);
}

TEST(GlPlatform, BadEglDeviceIndexNamesTheIndexAndTheDeviceCount) {
  ScopedEnv backend("TPPS_GL_BACKEND", nullptr);
  ScopedEnv device("TPPS_EGL_DEVICE", "99");
  const PlatformOptions options = platform_options_from_env({});
  ASSERT_EQ(options.egl_device, 99);
  const std::string count = std::to_string(list_egl_devices().size());
  for (BackendKind kind : {BackendKind::EglDevice, BackendKind::Auto}) {
    try {
      create_platform({kind, options.egl_device});
      ADD_FAILURE() << "no exception for " << to_string(kind);
    } catch (const InternalError& e) {
      const std::string message = e.what();
      std::cout << "    " << message << "\n";
      EXPECT_NE(message.find("99"), std::string::npos) << message;
      EXPECT_NE(message.find(count + " EGL device"), std::string::npos) << message;
      EXPECT_NE(message.find("TPPS_EGL_DEVICE"), std::string::npos) << message;
    }
  }
}

TEST(GlPlatform, ListsEglDevices) {
  const std::vector<std::string> devices = list_egl_devices();
  ASSERT_FALSE(devices.empty());
  for (const std::string& line : devices) std::cout << "    " << line << "\n";
  EXPECT_EQ(devices[0].rfind("0: ", 0), 0u) << devices[0];
}

TEST(GlPlatform, ExplicitDeviceIndexIsUsed) {
  std::unique_ptr<Platform> platform = create_platform({BackendKind::EglDevice, 0});
  EXPECT_NE(platform->description().find("EGL device 0 of"), std::string::npos)
      << platform->description();
}

}  // namespace
}  // namespace tpps::gl

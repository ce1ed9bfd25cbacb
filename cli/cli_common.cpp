#include "cli/cli_common.h"

#include <iostream>

#include "renderer/core/error.h"
#include "renderer/gl/driver.h"

namespace tpps::cli {

void add_backend_option(CLI::App& cmd, std::string& backend) {
  cmd.add_option("--backend", backend,
                 "GL backend: auto (EGL device, hardware first; then EGL surfaceless; then "
                 "OSMesa), egl-device, egl-surfaceless, osmesa. Env: TPPS_GL_BACKEND; "
                 "TPPS_EGL_DEVICE picks an EGL device by index")
      ->default_val("auto");
}

gl::PlatformOptions backend_options(const std::string& backend) {
  gl::PlatformOptions base;
  base.kind = gl::parse_backend_kind(backend);
  return gl::platform_options_from_env(base);
}

int guarded(const std::string& command, const std::function<int()>& body) {
  try {
    return body();
  } catch (const UserError& e) {
    std::cerr << "tpps " << command << ": error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const IoError& e) {
    std::cerr << "tpps " << command << ": error: " << e.what() << "\n";
    return kExitFailure;
  } catch (const gl::DrawCancelled& e) {
    std::cerr << "tpps " << command << ": error: " << e.what() << "\n";
    return kExitFailure;
  } catch (const std::exception& e) {
    std::cerr << "tpps " << command << ": internal error: " << e.what() << "\n";
    return kExitFailure;
  } catch (...) {
    std::cerr << "tpps " << command << ": internal error: unknown exception\n";
    return kExitFailure;
  }
}

}  // namespace tpps::cli

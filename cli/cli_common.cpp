#include "cli/cli_common.h"

#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>

#include <unistd.h>

#include "renderer/error.h"
#include "renderer/gl/driver.h"

namespace tpps::cli {

std::string read_input(const std::string& path) {
  if (path == "-") {
    std::ostringstream s;
    s << std::cin.rdbuf();
    return s.str();
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UserError("", "cannot read '" + path + "': " + std::strerror(errno), "bad_input");
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_file_atomic(const std::string& path, const std::vector<unsigned char>& bytes) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw UserError("", "cannot write '" + path + "': " + std::strerror(errno), "bad_output");
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      throw UserError("", "writing '" + path + "' failed", "bad_output");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    int err = errno;
    std::remove(tmp.c_str());
    throw UserError("", "cannot write '" + path + "': " + std::strerror(err), "bad_output");
  }
}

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
  } catch (const gl::DrawCancelled& e) {
    std::cerr << "tpps " << command << ": error: " << e.what() << "\n";
    return kExitFailure;
  } catch (const std::exception& e) {
    std::cerr << "tpps " << command << ": internal error: " << e.what() << "\n";
    return kExitFailure;
  }
}

}  // namespace tpps::cli

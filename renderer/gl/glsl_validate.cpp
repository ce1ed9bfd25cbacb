#include "renderer/gl/glsl_validate.h"

#include <mutex>
#include <regex>
#include <sstream>

#include <glslang/Public/ResourceLimits.h>
#include <glslang/Public/ShaderLang.h>

#include "renderer/core/error.h"

namespace tpps::gl {

namespace {
std::string source_line(const std::string& source, int line) {
  std::istringstream in(source);
  std::string text;
  for (int i = 1; std::getline(in, text); ++i)
    if (i == line) return text;
  return {};
}
}  // namespace

void validate_glsl(const std::string& source, bool fragment) {
  static std::once_flag init;
  std::call_once(init, [] { glslang::InitializeProcess(); });
  glslang::TShader shader(fragment ? EShLangFragment : EShLangVertex);
  const char* text = source.c_str();
  const int length = static_cast<int>(source.size());
  const char* name = fragment ? "render.frag" : "render.vert";
  shader.setStringsWithLengthsAndNames(&text, &length, &name, 1);
  if (shader.parse(GetDefaultResources(), 450, ECoreProfile, false, false, EShMsgDefault)) return;
  std::string log = shader.getInfoLog();
  std::string message = "generated GLSL does not compile: " + log;
  std::smatch m;
  if (std::regex_search(log, m, std::regex(R"(render\.(?:frag|vert):(\d+):)")))
    message += "  at line " + m[1].str() + ": " + source_line(source, std::stoi(m[1].str()));
  throw InternalError(message);
}

}  // namespace tpps::gl

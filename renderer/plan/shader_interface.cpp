#include "renderer/plan/shader_interface.h"

#include <cmath>
#include <cstdio>

namespace tpps::shader {

namespace {
std::string glsl_float(float x) {
  if (std::isinf(x)) return x > 0 ? "positive_infinity()" : "-positive_infinity()";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(x));
  std::string s = buf;
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}
}  // namespace

std::string glsl_interface() {
  std::string out = "// The output interface (renderer/plan/shader_interface.h).\n";
  for (int i = 0; i < kTargetCount; ++i) {
    const TargetInfo& t = kTargets[i];
    out += "#define LOC_" + std::string(t.macro) + " " + std::to_string(i) + "\n";
    out += "#define MISS_" + std::string(t.macro) + " vec4(" + glsl_float(t.miss[0]) + ", " + glsl_float(t.miss[1]) +
           ", " + glsl_float(t.miss[2]) + ", " + glsl_float(t.miss[3]) + ")\n";
  }
  return out + "\n";
}

}  // namespace tpps::shader

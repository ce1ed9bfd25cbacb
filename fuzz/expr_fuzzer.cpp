// libFuzzer target: expression text -> tpps::expr::parse; whatever parses is evaluated,
// emitted as GLSL and as text, re-parsed, and differentiated in u, v and w.
// expr::ParseError is the expected answer to bad input. Findings: any other exception, a
// crash, a sanitizer report, or a broken documented property:
//   - to_glsl / to_string / derivative of a parsed tree do not throw,
//   - parse(to_string(n)) evaluates exactly like n (when it stays within kMaxNesting).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "renderer/expr/expr.h"

namespace {

namespace ex = tpps::expr;

const std::string kNames[3] = {"p.x", "p.y", "p.z"};
const double kPoints[][3] = {{0, 0, 0}, {1, 1, 1}, {0.25, 0.5, 0.75}, {-1.5, 2.0, 1e-3}};

bool same(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

[[noreturn]] void finding(const char* what, const std::string& text) {
  std::fprintf(stderr, "expr_fuzzer: %s\n  input: %s\n", what, text.c_str());
  std::abort();
}

void exercise(const ex::NodePtr& n, const std::string& input, bool reparse) {
  for (const auto& p : kPoints) (void)ex::eval(*n, p[0], p[1], p[2]);
  (void)ex::to_glsl(*n, kNames);
  (void)ex::is_constant(*n);
  const std::string text = ex::to_string(*n);
  if (!reparse) return;
  ex::NodePtr again;
  try {
    again = ex::parse(text);
  } catch (const ex::ParseError& e) {
    // Canonical text may nest deeper (or be longer) than the input; anything else is a bug.
    const std::string m = e.message();
    if (m.find("nests deeper") == std::string::npos && m.find("longer than") == std::string::npos)
      finding(("to_string output does not re-parse: " + std::string(e.what()) + " text: " + text).c_str(),
              input);
    return;
  }
  for (const auto& p : kPoints)
    if (!same(ex::eval(*n, p[0], p[1], p[2]), ex::eval(*again, p[0], p[1], p[2])))
      finding(("parse(to_string(n)) evaluates differently; text: " + text).c_str(), input);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  ex::NodePtr n;
  try {
    n = ex::parse(input);
  } catch (const ex::ParseError&) {
    return 0;
  }
  if (!n) finding("parse returned null", input);
  exercise(n, input, true);
  for (int var = 0; var < 3; ++var) {
    ex::NodePtr d = ex::derivative(n, var);
    if (!d) finding("derivative returned null", input);
    exercise(d, input, false);
    if (var == 0) exercise(ex::derivative(d, 1), input, false);  // second derivative, as Newton's Jacobian terms nest
  }
  return 0;
}

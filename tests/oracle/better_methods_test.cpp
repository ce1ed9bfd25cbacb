// Issue 5's bar: newton and planes make zero wrong results on the stability suite (ambiguous
// cases allowed), march stays at or below its recorded count, nothing is NaN, and generic
// rays agree with the oracle to 1e-5 in t.
#include <map>

#include <gtest/gtest.h>

#include "renderer/accuracy/stability_families.h"
#include "renderer/accuracy/stability_run.h"
#include "renderer/render_device.h"

namespace tpps {
namespace {

RenderDevice& device() {
  static RenderDevice d(gl::PlatformOptions{});
  return d;
}

TEST(BetterMethods, StabilitySuiteAgainstTheOracle) {
  // Recorded wrong counts for march (seed 1, 2048 segments over 8 solids per family): two
  // sliver segments whose chord Newton's face roots miss (see README, accuracy).
  const std::map<std::string, long> march_recorded = {{"sliver", 4}};
  const auto rows = run_stability(device(), stability_families(1), {Method::Newton, Method::Planes, Method::March});
  ASSERT_EQ(rows.size(), 36u);
  for (const StabilityRow& row : rows) {
    SCOPED_TRACE(row.family + " / " + to_string(row.method));
    EXPECT_EQ(row.tally.segments, 2048);
    EXPECT_EQ(row.tally.non_finite, 0);
    long allowed = 0;
    if (row.method == Method::March && march_recorded.count(row.family)) allowed = march_recorded.at(row.family);
    EXPECT_LE(row.tally.wrong, allowed);
    if (row.family == "generic" || row.family == "offset-1e4" || row.family == "scaled-1e-4")
      EXPECT_LE(row.tally.max_t_error, 1e-5);
  }
}

}  // namespace
}  // namespace tpps

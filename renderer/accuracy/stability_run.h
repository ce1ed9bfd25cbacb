#pragma once
// `tpps stability`: every family run with each method and judged against the oracle's
// exact answer; the table as JSON and as markdown. No I/O here.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "renderer/accuracy/compare.h"
#include "renderer/accuracy/stability_families.h"
#include "renderer/gl/render_device.h"

namespace tpps {

/// One table row: family × method.
struct StabilityRow {
  std::string family;
  Method method = Method::NewtonFd;
  Tally tally;
  /// The first few wrong segments, to reproduce them (`tpps stability --json`).
  struct Example {
    Segment segment;
    Solid solid;
    SegmentHit method, exact;
  };
  std::vector<Example> wrong_examples;
};

/// Runs `families` with each of `methods` (GPU segment mode or the CPU oracle). The method
/// receives the segments as they are (the GPU rounds them to float); the reference is the
/// exact answer for the doubles.
std::vector<StabilityRow> run_stability(RenderDevice& device, const std::vector<StabilityFamily>& families,
                                        const std::vector<Method>& methods, const Tolerance& tolerance = {},
                                        const MethodOptions& options = {});

/// {"tolerance", "rows": [{"family", "method", "segments", "agree", "wrong", ...}]}.
nlohmann::json stability_json(const std::vector<StabilityRow>& rows, const Tolerance& tolerance);

/// The table in markdown: family | method | segments | wrong | ambiguous | NaN/Inf | max t error.
std::string stability_markdown(const std::vector<StabilityRow>& rows);

}  // namespace tpps

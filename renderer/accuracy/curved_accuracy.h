#pragma once
// Accuracy of a GPU method on any solid (curved, non-convex) against the CPU reference in
// double precision (renderer/reference): the same pixel rays, hit/miss agreement and depth
// error. No ambiguity test here (it needs the polytope of a faceted solid): a disagreement
// is a mismatch; tolerance as in compare.h (|Δt|·|Q−P| ≤ depth_relative · scene size).
#include <nlohmann/json.hpp>

#include "renderer/accuracy/accuracy_report.h"

namespace tpps {

struct CurvedAccuracy {
  Method method = Method::Newton;
  int width = 0, height = 0;
  long pixels = 0, hits_method = 0, hits_reference = 0;
  long holes = 0, spurious = 0, depth_off = 0;  // mismatches by cause
  ErrorStats t_error;                           // over pixels both hit
};

/// Traces every pixel ray (float-rounded, as the GPU receives it) with `method` and with the
/// CPU reference.
CurvedAccuracy run_curved_accuracy(RenderDevice& device, const Scene& scene, Method method,
                                   double depth_relative = Tolerance{}.depth_relative);

/// {"method", "against": "reference", "image", "coverage", "depth"}.
nlohmann::json curved_accuracy_json(const CurvedAccuracy& report);

}  // namespace tpps

#pragma once
// The cost floor: a plan with the same targets and read-back as a real one, drawn as one
// tile, whose fragment program only writes constants.
#include "renderer/plan/render_plan.h"

namespace tpps::bench {

/// `plan` with its fragment program replaced by the null program.
RenderPlan null_plan(RenderPlan plan);

}  // namespace tpps::bench

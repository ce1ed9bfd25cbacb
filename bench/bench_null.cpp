#include "bench/bench_null.h"

#include "renderer/plan/shader_codegen.h"

namespace tpps::bench {

RenderPlan null_plan(RenderPlan plan) {
  plan.fragment_source = R"(#version 450 core
// Null program: constant outputs into the same five targets (the floor of a frame's cost).
layout(location = 0) out vec4 out_color;
layout(location = 1) out vec4 out_depth;
layout(location = 2) out vec4 out_normal;
layout(location = 3) out vec4 out_entry;
layout(location = 4) out vec4 out_exit;
void main() {
  out_color = vec4(0.5, 0.5, 0.5, 1.0);
  out_depth = vec4(1.0, 0.5, 0.5, 0.0);
  out_normal = vec4(0.0, 0.0, 1.0, 0.0);
  out_entry = vec4(0.0);
  out_exit = vec4(0.0);
}
)";
  plan.program_key = source_hash(plan.vertex_source + '\0' + plan.fragment_source);
  plan.tile_size = 1 << 14;  // the floor: one tile, no waiting between tiles
  plan.footprint.reset();  // and every pixel of the image
  return plan;
}

}  // namespace tpps::bench

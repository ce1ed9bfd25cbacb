// tpps fragment program, part 4 of 4: n x n stratified segments per pixel (SAMPLES_PER_AXIS),
// nearest hit over all solids, Lambert shading, and every output channel.

// Solid s traced by `intersect` into the nearest hit so far (ties: the lower solid index).
#define TRACE_SOLID(s, intersect) {                                                    \
    vec2 span;                                                                        \
    if (solid_span(s, P, Q, span)) {                                                  \
      Hit h = intersect(s, P, Q, span);                                               \
      iterations += h.iterations;                                                     \
      if (h.hit && (solid < 0 || h.t_in < best.t_in || (h.t_in == best.t_in && s < solid))) { \
        best = h;                                                                     \
        solid = s;                                                                    \
      }                                                                               \
    }                                                                                 \
  }

// Nearest hit of P→Q over all solids; `solid` is -1 on a miss. A program of several methods
// (auto's per-solid choice) traces each method's solids in a loop of their own
// (SOLID_GROUPS, generated), so every call is to one method: llvmpipe runs both sides of a
// branch it cannot prove uniform, and a dispatch per solid would run newton for every solid.
Hit trace(vec3 P, vec3 Q, out int solid, inout int iterations) {
  Hit best = no_hit();
  solid = -1;
#ifdef SOLID_GROUPS
  SOLID_GROUPS
#else
  for (int s = 0; s < NUM_SOLIDS; ++s) TRACE_SOLID(s, method_intersect)
#endif
  return best;
}

void main() {
  const int n = SEGMENT_MODE ? 1 : SAMPLES_PER_AXIS;
  int iterations = 0;
  int covered = 0;
  vec3 shaded_sum = vec3(0.0);
  Hit first = no_hit();  // the nearest hit among the samples feeds the data channels
  int first_solid = -1;
  vec3 first_normal = vec3(0.0);
  float first_length = 0.0;
  for (int sy = 0; sy < n; ++sy) {
    for (int sx = 0; sx < n; ++sx) {
      vec3 P, Q;
      fragment_segment((vec2(sx, sy) + 0.5) / float(n), P, Q);
      int solid;
      Hit h = trace(P, Q, solid, iterations);
      if (solid < 0) continue;
      vec3 normal = vec3(0.0);
      if (WANT_NORMAL) normal = method_normal(solid, P, Q, h, -u_right, -u_up, normalize(u_forward));
      float lambert = max(dot(normal, -u_light_dir), 0.0);
      shaded_sum += solid_color(solid) * (0.15 + 0.85 * lambert);
      covered += 1;
      if (first_solid < 0 || h.t_in < first.t_in) {
        first = h;
        first_solid = solid;
        first_normal = normal;
        first_length = length(Q - P);
      }
    }
  }
  if (first_solid < 0) {
    out_color = color_output(u_background);
    if (WRITE_DATA) {
      out_depth = MISS_DEPTH;  // the miss values (renderer/plan/shader_interface.h)
      out_normal = vec4(MISS_NORMAL.xyz, float(iterations));
      out_entry = MISS_ENTRY;
      out_exit = MISS_EXIT;
    }
    if (WRITE_INTERVALS) {
      out_more0 = MISS_MORE0;
      out_more1 = MISS_MORE1;
    }
    return;
  }
  // Straight (not premultiplied) alpha: coverage over the background.
  float coverage = float(covered) / float(n * n);
  float alpha = coverage + (1.0 - coverage) * u_background.a;
  vec3 rgb = (shaded_sum / float(n * n) + (1.0 - coverage) * u_background.a * u_background.rgb) / alpha;
  out_color = color_output(vec4(rgb, alpha));
  if (WRITE_DATA) {
    out_depth = vec4(first.t_in * first_length * u_length_unit, first.t_in, first.t_out, float(first_solid));
    out_normal = vec4(first_normal, float(iterations));
    out_entry = vec4(first.uvw_in, float(first.face_in));
    out_exit = vec4(first.uvw_out, float(first.face_out));
  }
  if (WRITE_INTERVALS) {
    out_more0 = first.more[0];
    out_more1 = vec4(first.more[1].xyz, float(max(first.count, 1)));
  }
}

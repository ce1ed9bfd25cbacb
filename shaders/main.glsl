// tpps fragment program, part 4 of 4: one segment per fragment, nearest hit over all
// solids, Lambert shading, and every output channel.

float positive_infinity() { return uintBitsToFloat(0x7f800000u); }

// The segment of this fragment: the camera ray of the pixel (api.md "Pixel rays"), or the
// segment stored at this texel in intersect mode.
void fragment_segment(out vec3 P, out vec3 Q) {
  if (u_mode == 1) {
    ivec2 texel = ivec2(gl_FragCoord.xy);
    P = texelFetch(u_seg_p, texel, 0).xyz;
    Q = texelFetch(u_seg_q, texel, 0).xyz;
    return;
  }
  // gl_FragCoord has its origin at the bottom left; image rows count from the top.
  vec2 image_xy = vec2(gl_FragCoord.x, float(u_size.y) - gl_FragCoord.y);
  float sx = (2.0 * image_xy.x / float(u_size.x) - 1.0) * u_extent.x;
  float sy = (1.0 - 2.0 * image_xy.y / float(u_size.y)) * u_extent.y;
  if (u_orthographic == 1) {
    P = u_eye + sx * u_right + sy * u_up;
    Q = P + u_forward * u_far;
  } else {
    P = u_eye;
    Q = u_eye + normalize(u_forward + sx * u_right + sy * u_up) * u_far;
  }
}

void main() {
  vec3 P, Q;
  fragment_segment(P, Q);
  Hit best = no_hit();
  int best_solid = -1;
  int iterations = 0;
  for (int s = 0; s < NUM_SOLIDS; ++s) {
    if (!solid_may_hit(s, P, Q)) continue;
    Hit h = method_intersect(s, P, Q);
    iterations += h.iterations;
    if (h.hit && (best_solid < 0 || h.t_in < best.t_in)) {
      best = h;
      best_solid = s;
    }
  }
  if (best_solid < 0) {
    out_color = u_background;
    out_depth = vec4(positive_infinity(), -1.0, -1.0, -1.0);
    out_normal = vec4(0.0, 0.0, 0.0, float(iterations));
    out_entry = vec4(0.0, 0.0, 0.0, -1.0);
    out_exit = vec4(0.0, 0.0, 0.0, -1.0);
    return;
  }
  vec3 n = vec3(0.0);
  if (u_want_normal == 1) {
    vec3 k = normalize(u_forward);
    n = method_normal(best_solid, P, Q, best, -u_right, -u_up, k);  // the paper's i, j, k
  }
  float lambert = max(dot(n, -u_light_dir), 0.0);
  out_color = vec4(solid_color(best_solid) * (0.15 + 0.85 * lambert), 1.0);
  out_depth = vec4(best.t_in * length(Q - P), best.t_in, best.t_out, float(best_solid));
  out_normal = vec4(n, float(iterations));
  out_entry = vec4(best.uvw_in, float(best.face_in));
  out_exit = vec4(best.uvw_out, float(best.face_out));
}

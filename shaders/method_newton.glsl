// tpps fragment program, part 3 of 4: method "newton" — the paper's six face systems done
// right: the analytic Jacobian (symbolic derivatives of the weights, generated as
// solid_eval), convergence on the step and the residual, a watertight acceptance band at
// face borders, seeds inside the solid's bounds span (several for curved solids), the
// normal from dM/dx × dM/dy at the hit instead of three extra solves, and segments that
// start or end inside the solid (from the crossing direction of the first and last
// roots). Convex semantics: entry = first root, exit = last root
// (method "march" reports every interval of a non-convex solid).

Hit method_intersect(int solid, vec3 P, vec3 Q, vec2 span) {
  Hit h = no_hit();
  vec3 D = Q - P;
  bool curved = SOLID_CURVED[solid];
  int nseeds = curved ? 5 : 1;
  int dir_lo = 2, dir_hi = -2;  // range of the crossing directions over all roots
  for (int face = 0; face < 6; ++face) {
    if (!face_may_hit(solid, face, P, D)) continue;
    for (int k = 0; k < nseeds; ++k) {
      vec3 r, n, inward;
      if (!face_root(solid, face, k, P, D, span, curved, r, n, inward, h.iterations)) continue;
      int dir = crossing_direction(n, inward, D);
      dir_lo = min(dir_lo, dir);
      dir_hi = max(dir_hi, dir);
      if (dot(n, D) > 0.0) n = -n;  // against the ray at the entry
      h.hit = true;
      if (r.z < h.t_in) {
        h.t_in = r.z;
        h.face_in = face;
        h.uvw_in = face_uvw(face, r.xy);
        h.normal = length(n) > 0.0 ? normalize(n) : -normalize(D);
      }
      if (r.z > h.t_out) {
        h.t_out = r.z;
        h.face_out = face;
        h.uvw_out = face_uvw(face, r.xy);
      }
    }
  }
  if (!h.hit) return h;
  // One distinct crossing: the segment starts inside (every face there says it leaves) or
  // ends inside (every face says it enters); mixed or undecided directions mean a touch.
  // With two or more crossings (entry and exit) the directions are not needed.
  // One distinct crossing: the segment starts inside (every face there says it leaves) or
  // ends inside (every face says it enters); mixed or undecided directions mean a touch.
  // With two or more crossings (entry and exit) the directions are not needed. (A point
  // inversion would settle the rare vertex cases too, but llvmpipe runs a loop body at least
  // once per pixel: it cost half the speed.)
  if (h.t_out - h.t_in <= 1e-6) {
    if (dir_hi < 0) {
      h.t_in = 0.0;
      h.face_in = -1;
      h.normal = -normalize(D);
    } else if (dir_lo > 0) {
      h.t_out = 1.0;
      h.face_out = -1;
    }
  }
  return h;
}

vec3 method_normal(int solid, vec3 P, vec3 Q, Hit h, vec3 basis_i, vec3 basis_j, vec3 basis_k) {
  return h.normal;
}

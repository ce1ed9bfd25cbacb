// tpps: raster-newton's exit-pass searches (shaders/method_raster_newton.glsl calls them where
// RASTER_EXIT_PASS is defined). shader_codegen.cpp includes this file, after solve_face.glsl
// and solve_inside.glsl, only in programs that draw the exit pass (draws_exit_pass): an
// image's program holds none of it.

// Newton on face `face` of `solid` from `seed` (at most `max_steps` steps), deflated at
// `avoid` (a root already found): each step of Newton's method on F / |x - avoid|^2 is the plain step u = J^-1 F divided by
// 1 - 2 (x - avoid) . u / |x - avoid|^2 (Sherman-Morrison on the deflated Jacobian), which
// steers the iterate away from `avoid` and towards another root. True with an accepted root
// (inside the watertight band, apart from `avoid`) in `root` and its normal in `n`.
bool deflated_root(int solid, int face, vec3 P, vec3 D, vec3 seed, vec3 avoid, int max_steps, inout vec3 root, inout vec3 n,
                   inout int iterations) {
  vec3 x = seed;
  float residual_tol = face_residual_tolerance(P, D);
  for (int i = 0; i < max_steps; ++i) {
    mat3 dM;
    vec3 F, a, b;
    if (!face_system(solid, face, P, D, x, F, dM, a, b)) return false;
    vec3 u = inverse(mat3(a, b, -D)) * F;
    vec3 away = x - avoid;
    float d2 = dot(away, away);
    iterations += 1;
    if (length(F) <= residual_tol && d2 > 1e-8) {
      vec3 r = x - u;
      if (!accept_root(solid, face, P, D, r)) return false;
      root = r;
      n = cross(a, b);
      return true;
    }
    float scale = 1.0 - 2.0 * dot(away, u) / max(d2, 1e-30);
    x -= abs(scale) > 1e-6 ? u / scale : u;
    if (any(isnan(x)) || any(greaterThan(abs(x - 0.5), vec3(2.0)))) return false;
  }
  return false;
}

// The exit of a ray that is inside `solid` just beyond the entering root `root` of `face`:
// bisection on the inside test (solve_inside.glsl) from there to the far end of the bounds
// span, then the face nearest the last inside point (march_face), where Newton polishes the
// bisected point (at most `max_steps` steps; kept as it is when that fails). True with the exit in (root, n, face);
// false, leaving them, when the ray is not inside just beyond the root.
bool exit_beyond(int solid, vec3 P, vec3 D, vec2 span, int max_steps, inout vec3 root, inout vec3 n, inout int face,
                 inout int iterations) {
  float eps = 1e-4 * (span.y - span.x);
  vec3 q = face_uvw(face, root.xy);
  if (!(root.z + eps < span.y) || !inside_at(solid, P, D, root.z + eps, q, iterations)) return false;
  float t = bisect_boundary(solid, P, D, root.z + eps, span.y, q, iterations);
  vec3 march_normal;
  int f = march_face(solid, q, D, false, march_normal);
  vec3 seed = vec3(face_xy(f, clamp(q, 0.0, 1.0)), t), r2, n2, inward2;
  if (newton_face_steps(solid, f, P, D, seed, false, min(u_max_iterations, max_steps), r2, n2, inward2, iterations) &&
      accept_root(solid, f, P, D, r2) && abs(r2.z - t) <= 1e-3 * (span.y - span.x)) {
    root = r2;
    n = n2;
  } else {
    root = seed;
    n = march_normal;
  }
  face = f;
  return true;
}

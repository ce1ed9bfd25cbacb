// tpps fragment program, part 3 of 4: method "newton-fd", the paper's algorithm, faithfully.
// Six face systems F(x, y, z) = M(face; x, y) - N(z), N(z) = P(1 - z) + Q z; Newton from
// σ⁽⁰⁾ = 0 with a central-difference Jacobian (step Δ). Where the paper's text is vague the
// authors' published program (tpps-raycast, raycast.glsl) decides: a Jacobian is singular
// when |det J| < Δ (identity at the first step, no solution later); iterate while the step
// is ≥ Δ, at most max_iterations times, and keep the last iterate; a solution counts when
// every parameter lies in the open interval (0, 1); the search stops after two accepted
// faces; entry = min t, exit = max t. Normal: the gradient of the hit distance under shifts
// of the ray origin along the camera basis, direction kept (three more full solves).

vec3 nfd_system(int solid, int face, vec3 P, vec3 Q, vec3 sigma) {
  return solid_point(solid, face_uvw(face, sigma.xy)) - mix(P, Q, sigma.z);
}

// Newton on one face system, as the authors' program does it: the last iterate after the
// step falls below Δ or after max_iterations; false only at a singular Jacobian after the
// first step or a non-finite iterate.
bool nfd_solve(int solid, int face, vec3 P, vec3 Q, out vec3 sigma, inout int iterations) {
  sigma = vec3(0.0);
  float d = u_delta;
  float step_length = 1.0e30;
  for (int i = 0; i < u_max_iterations && step_length >= d; ++i) {
    vec3 F = nfd_system(solid, face, P, Q, sigma);
    vec3 jx = (nfd_system(solid, face, P, Q, sigma + vec3(d, 0, 0)) -
               nfd_system(solid, face, P, Q, sigma - vec3(d, 0, 0))) / (2.0 * d);
    vec3 jy = (nfd_system(solid, face, P, Q, sigma + vec3(0, d, 0)) -
               nfd_system(solid, face, P, Q, sigma - vec3(0, d, 0))) / (2.0 * d);
    vec3 jz = (nfd_system(solid, face, P, Q, sigma + vec3(0, 0, d)) -
               nfd_system(solid, face, P, Q, sigma - vec3(0, 0, d))) / (2.0 * d);
    mat3 J = mat3(jx, jy, jz);  // columns ∂F/∂x, ∂F/∂y, ∂F/∂z
    float det = determinant(J);
    vec3 step;
    if (!(abs(det) >= d)) {     // singular (|det| < Δ, NaN or inf), as the authors' program
      if (i > 0) return false;  // singular after the first step: no solution
      step = F;                 // the paper: identity in place of a singular first Jacobian
    } else {
      step = inverse(J) * F;
    }
    sigma -= step;
    iterations += 1;
    if (any(isnan(sigma)) || any(isinf(sigma))) return false;
    step_length = length(step);
  }
  return true;
}

Hit method_intersect(int solid, vec3 P, vec3 Q, vec2 span) {
  Hit h = no_hit();
  int accepted = 0;
  for (int face = 0; face < 6 && accepted < 2; ++face) {
    vec3 s;
    if (!nfd_solve(solid, face, P, Q, s, h.iterations)) continue;
    if (any(lessThanEqual(s, vec3(0.0))) || any(greaterThanEqual(s, vec3(1.0)))) continue;  // open (0, 1)
    accepted += 1;
    h.hit = true;
    if (s.z < h.t_in) {
      h.t_in = s.z;
      h.face_in = face;
      h.uvw_in = face_uvw(face, s.xy);
    }
    if (s.z > h.t_out) {
      h.t_out = s.z;
      h.face_out = face;
      h.uvw_out = face_uvw(face, s.xy);
    }
  }
  return h;
}

// δ(P, Q): distance from P to where P→Q enters the solid; negative when it misses.
float nfd_distance(int solid, vec3 P, vec3 Q) {
  Hit h = method_intersect(solid, P, Q, vec2(0.0, 1.0));
  return h.hit ? h.t_in * length(Q - P) : -1.0;
}

// The normal of the authors' program (calcNormal): d = (δ(P + iΔ, Q + iΔ) - δ(P, Q), ... j
// ..., ... k ...), n = d / |d| in the camera basis — the ray origin moves and its direction
// stays. (Keeping Q fixed instead, as the text can be read, tilts the normals by ~20°.)
// Where a shifted ray misses (silhouettes), the opposite one-sided difference is used.
vec3 method_normal(int solid, vec3 P, vec3 Q, Hit h, vec3 basis_i, vec3 basis_j, vec3 basis_k) {
  float d0 = h.t_in * length(Q - P);
  vec3 axes[3] = vec3[3](basis_i, basis_j, basis_k);
  vec3 n = vec3(0.0);
  for (int a = 0; a < 3; ++a) {
    vec3 shift = axes[a] * u_delta;
    float dp = nfd_distance(solid, P + shift, Q + shift);
    float g = 0.0;
    if (dp >= 0.0) {
      g = dp - d0;
    } else {
      float dm = nfd_distance(solid, P - shift, Q - shift);
      if (dm >= 0.0) g = d0 - dm;
    }
    n += g * axes[a];
  }
  return length(n) > 0.0 ? normalize(n) : -normalize(Q - P);
}

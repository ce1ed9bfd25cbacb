// tpps fragment program, part 3 of 4: method "newton" — the paper's six face systems done
// right: the analytic Jacobian (symbolic derivatives of the weights, generated as
// solid_eval), convergence on the step and the residual, a watertight acceptance band at
// face borders, seeds inside the solid's bounds span (several for curved solids), and the
// normal from dM/dx × dM/dy at the hit instead of three extra solves.

const float kBand = 1e-5;      // accept face parameters in [-kBand, 1 + kBand] (watertight edges)
const float kBandT = 1e-6;     // and t in [-kBandT, 1 + kBandT]
const float kStepTol = 4e-7;   // converged when the step is below this (parameters ~ 1)

// Newton on one face system from `seed`; true with the root in `root` when it converged.
bool newton_face(int solid, int face, vec3 P, vec3 D, vec3 seed, bool curved, out vec3 root,
                 out vec3 normal, inout int iterations) {
  vec3 s = seed;
  root = s;
  normal = vec3(0.0);
  float residual_tol = 2e-7 * (length(P) + length(P + D));
  for (int i = 0; i < u_max_iterations; ++i) {
    mat3 dM;
    vec3 F = solid_eval(solid, face_uvw(face, s.xy), dM) - (P + s.z * D);
    vec3 a, b;
    face_columns(dM, face, a, b);
    if (i > 0 && length(F) <= residual_tol) {  // converged on the residual
      root = s;
      normal = cross(a, b);
      return true;
    }
    mat3 J = mat3(a, b, -D);
    float det = determinant(J);
    if (!(abs(det) > 1e-12 * length(a) * length(b) * length(D))) return false;  // singular face
    vec3 step = inverse(J) * F;
    s -= step;
    iterations += 1;
    if (any(isnan(s)) || any(isinf(s))) return false;
    if (length(step) < kStepTol) {  // converged on the step
      root = s;
      normal = cross(a, b);
      return true;
    }
    // A planar face has one root: once the iterate settles far outside the face, stop.
    if (!curved && i > 0 && (any(greaterThan(abs(s - 0.5), vec3(2.0))))) return false;
    if (any(greaterThan(abs(s), vec3(1e4)))) return false;  // diverging
  }
  return false;
}

bool in_band(vec3 s) {
  return all(greaterThanEqual(s.xy, vec2(-kBand))) && all(lessThanEqual(s.xy, vec2(1.0 + kBand))) &&
         s.z >= -kBandT && s.z <= 1.0 + kBandT;
}

Hit method_intersect(int solid, vec3 P, vec3 Q, vec2 span) {
  Hit h = no_hit();
  vec3 D = Q - P;
  bool curved = SOLID_CURVED[solid];
  float mid = 0.5 * (span.x + span.y);
  vec3 seeds[5] = vec3[5](vec3(0.5, 0.5, mid), vec3(0.5, 0.5, span.x), vec3(0.5, 0.5, span.y),
                          vec3(0.15, 0.15, mid), vec3(0.85, 0.85, mid));
  int nseeds = curved ? 5 : 1;
  for (int face = 0; face < 6; ++face) {
    for (int k = 0; k < nseeds; ++k) {
      vec3 r, n;
      if (!newton_face(solid, face, P, D, seeds[k], curved, r, n, h.iterations)) continue;
      if (!in_band(r)) continue;
      r = clamp(r, 0.0, 1.0);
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
  return h;
}

vec3 method_normal(int solid, vec3 P, vec3 Q, Hit h, vec3 basis_i, vec3 basis_j, vec3 basis_k) {
  return h.normal;
}

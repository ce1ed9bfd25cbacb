// tpps fragment program, shared by "newton" and "march": Newton on one face system with the
// analytic Jacobian (solid_eval), converging on the step or the residual.

const float kBand = 1e-5;      // accept face parameters in [-kBand, 1 + kBand] (watertight edges)
const float kBandT = 1e-6;     // and t in [-kBandT, 1 + kBandT]
const float kStepTol = 4e-7;   // converged when the step is below this (parameters ~ 1)

// The derivative of M along the fixed parameter of `face`, signed to point into the solid;
// zero where a column of dM (nearly) vanishes — the parametrization collapses there (a
// tetrahedron's apex, its edge v = 0, a pole) and the sign of the orientation flips across it,
// so within float32 of the collapse it does not tell on which side the solid lies.
vec3 inward_direction(mat3 dM, int face) {
  vec3 len2 = vec3(dot(dM[0], dM[0]), dot(dM[1], dM[1]), dot(dM[2], dM[2]));  // squared: 1e-4 in length
  if (min(min(len2.x, len2.y), len2.z) < 1e-8 * max(max(len2.x, len2.y), len2.z)) return vec3(0.0);
  return dM[face / 2] * ((face & 1) == 0 ? 1.0 : -1.0);
}

// The residual below which a face system counts as solved (world length, relative to the segment).
float face_residual_tolerance(vec3 P, vec3 D) { return 2e-7 * (length(P) + length(P + D)); }

// The face system F(x, y, t) = M(face; x, y) - (P + t D) at s: F, and its Jacobian's columns
// a = dM/dx, b = dM/dy (J = (a, b, -D)) with dM; false where J is singular (to 1e-12 of the
// product of the column lengths).
bool face_system(int solid, int face, vec3 P, vec3 D, vec3 s, out vec3 F, out mat3 dM, out vec3 a, out vec3 b) {
  F = solid_eval(solid, face_uvw(face, s.xy), dM) - (P + s.z * D);
  face_columns(dM, face, a, b);
  return abs(determinant(mat3(a, b, -D))) > 1e-12 * length(a) * length(b) * length(D);
}

// Newton on F(x, y, t) = M(face; x, y) - (P + t D) from `seed`, at most `max_iterations`
// steps; true with the root in `root` when it converged (it may lie outside [0, 1]). There,
// `normal` = dM/dx × dM/dy and `inward` = inward_direction (zero at a collapse).
// `leave_early`: give up once the iterate is far outside the face (a planar face's one root,
// or a polish from a seed that should be close: raster-newton).
bool newton_face_steps(int solid, int face, vec3 P, vec3 D, vec3 seed, bool leave_early, int max_iterations,
                       out vec3 root, out vec3 normal, out vec3 inward, inout int iterations) {
  vec3 s = seed;
  root = s;
  normal = vec3(0.0);
  inward = vec3(0.0);
  float residual_tol = face_residual_tolerance(P, D);
  for (int i = 0; i < max_iterations; ++i) {
    mat3 dM;
    vec3 F, a, b;
    if (!face_system(solid, face, P, D, s, F, dM, a, b)) {  // singular face
      // Where the face collapses (a tetrahedron's apex, a pole) the Jacobian is singular at
      // the root itself; a bilinear face reaches it in one step. Reached, it is a root.
      if (i == 0 || !(length(F) <= residual_tol)) return false;
      root = s;
      normal = cross(a, b);
      inward = inward_direction(dM, face);
      return true;
    }
    vec3 step = inverse(mat3(a, b, -D)) * F;
    if (i > 0 && length(F) <= residual_tol) {  // converged on the residual: polish once
      root = s - step;
      normal = cross(a, b);
      inward = inward_direction(dM, face);
      iterations += 1;
      return true;
    }
    s -= step;
    iterations += 1;
    if (any(isnan(s)) || any(isinf(s))) return false;
    if (length(step) < kStepTol) {  // converged on the step
      // Near a root |F| = |J step| <= (|a| + |b| + |D|) |step|. A short step from a large
      // residual is a stall, no root: the ray lies in the face's plane, where the system is
      // singular up to rounding.
      if (!(length(F) <= residual_tol + 2.0 * kStepTol * (length(a) + length(b) + length(D)))) return false;
      root = s;
      normal = cross(a, b);
      inward = inward_direction(dM, face);
      return true;
    }
    // A planar face has one root: once the iterate settles far outside the face, stop.
    if (leave_early && any(greaterThan(abs(s - 0.5), vec3(2.0)))) return false;
    if (any(greaterThan(abs(s), vec3(1e4)))) return false;  // diverging
  }
  return false;
}

// newton_face_steps with method_options.max_iterations; `curved` faces may have several
// roots, so the search goes on outside the face.
bool newton_face(int solid, int face, vec3 P, vec3 D, vec3 seed, bool curved, out vec3 root,
                 out vec3 normal, out vec3 inward, inout int iterations) {
  return newton_face_steps(solid, face, P, D, seed, !curved, u_max_iterations, root, normal, inward, iterations);
}

bool in_band(vec3 s) {
  return all(greaterThanEqual(s.xy, vec2(-kBand))) && all(lessThanEqual(s.xy, vec2(1.0 + kBand))) &&
         s.z >= -kBandT && s.z <= 1.0 + kBandT;
}

// Seeds for the face systems: one for faceted solids (each planar face has one root), five
// spread over the face and the bounds span for curved ones (several roots per face).
vec3 face_seed(int k, vec2 span) {
  float mid = 0.5 * (span.x + span.y);
  if (k == 0) return vec3(0.5, 0.5, mid);
  if (k == 1) return vec3(0.5, 0.5, span.x);
  if (k == 2) return vec3(0.5, 0.5, span.y);
  if (k == 3) return vec3(0.15, 0.15, mid);
  if (k == 4) return vec3(0.85, 0.85, mid);
  if (k == 5) return vec3(0.15, 0.85, mid);
  return vec3(0.85, 0.15, mid);
}

// How P + t D crosses a face at a root: +1 entering, -1 leaving, 0 undecided (a collapsed
// parametrization there). The face normal is oriented by the inward parameter direction.
int crossing_direction(vec3 normal, vec3 inward, vec3 D) {
  float side = dot(normal, inward);
  vec3 n = side < 0.0 ? -normal : normal;
  float along = dot(n, D);
  bool decided = abs(side) > 1e-6 * length(normal) * length(inward) && abs(along) > 1e-6 * length(n) * length(D);
  return decided ? (along > 0.0 ? 1 : -1) : 0;
}

// crossing_direction of `face` at the parameters `uvw` on it (on a planar face the normal's
// direction and the side the solid lies on are the same everywhere, so its centre decides where
// the parametrization collapses at a root, as at a tetrahedron's vertex B, v = w = 0).
int face_crossing_direction(int solid, int face, vec3 uvw, vec3 D) {
  mat3 dM;
  solid_eval(solid, uvw, dM);
  vec3 a, b;
  face_columns(dM, face, a, b);
  return crossing_direction(cross(a, b), inward_direction(dM, face), D);
}

// Whether a converged root of `face` counts: inside the watertight band (then clamped to
// [0, 1]), or where the face collapses, a root whose clamped parameters give the same point.
bool accept_root(int solid, int face, vec3 P, vec3 D, inout vec3 root) {
  if (in_band(root)) {
    root = clamp(root, 0.0, 1.0);
    return true;
  }
  // Where a face collapses (a tetrahedron's apex, a pole), its free parameter is arbitrary at
  // the root and Newton may leave it outside [0, 1]: the root still counts when the clamped
  // parameters give the same point.
  if (root.z < -kBandT || root.z > 1.0 + kBandT || any(isnan(root))) return false;
  vec3 clamped = clamp(root, 0.0, 1.0);
  vec3 X = P + clamped.z * D;
  if (length(solid_point(solid, face_uvw(face, clamped.xy)) - X) > 1e-6 * (length(P) + length(P + D))) return false;
  root = clamped;
  return true;
}

// Seed k on `face`: true with an accepted root (inside the watertight band, clamped to
// [0, 1]) in `root`; `normal` and `inward` as for newton_face.
bool face_root(int solid, int face, int k, vec3 P, vec3 D, vec2 span, bool curved, out vec3 root,
               out vec3 normal, out vec3 inward, inout int iterations) {
  if (!newton_face(solid, face, P, D, face_seed(k, span), curved, root, normal, inward, iterations)) return false;
  return accept_root(solid, face, P, D, root);
}
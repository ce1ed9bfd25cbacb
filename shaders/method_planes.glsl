// tpps fragment program, part 3 of 4: method "planes", the closed form for convex faceted
// solids. The face planes come from the point equation at plan time (double precision on
// the CPU, renderer/face_planes.cpp); here the segment is clipped against them
// (Cyrus–Beck): no iteration for t. The parameters at entry/exit are recovered by a short
// Gauss–Newton inversion of M on the hit face (diagnostic channels only).

// (x, y) on `face` with M(face; x, y) closest to X.
vec2 planes_invert(int solid, int face, vec3 X, inout int iterations) {
  vec2 xy = vec2(0.5);
  for (int i = 0; i < 8; ++i) {
    mat3 dM;
    vec3 r = solid_eval(solid, face_uvw(face, xy), dM) - X;
    vec3 a, b;
    face_columns(dM, face, a, b);
    mat2 N = mat2(dot(a, a), dot(a, b), dot(a, b), dot(b, b));
    float det = determinant(N);
    if (!(abs(det) > 0.0)) break;
    vec2 step = inverse(N) * vec2(dot(a, r), dot(b, r));
    xy = clamp(xy - step, 0.0, 1.0);
    iterations += 1;
    if (length(step) < 1e-6) break;
  }
  return xy;
}

Hit method_intersect(int solid, vec3 P, vec3 Q, vec2 span) {
  Hit h = no_hit();
  vec3 D = Q - P;
  // The clip in `real` (float, or double with method_options.precision "double"); the
  // segment's endpoints arrive in float either way.
  real3 Pr = real3(P);
  real3 Dr = real3(Q) - Pr;
  real t0 = 0.0, t1 = 1.0;
  int f0 = -1, f1 = -1;
  vec3 n0 = vec3(0.0);
  for (int i = PLANE_START[solid]; i < PLANE_START[solid + 1]; ++i) {
    real3 n = u_planes[i].xyz;
    real num = u_planes[i].w - dot(n, Pr);  // inside: t * dot(n, D) <= num
    real den = dot(n, Dr);
    if (den < 0.0) {
      real t = num / den;  // entering
      if (t > t0 || (f0 < 0 && t == t0)) {
        t0 = t;
        f0 = u_plane_face[i];
        n0 = vec3(n);
      }
    } else if (den > 0.0) {
      real t = num / den;  // leaving
      if (t < t1 || (f1 < 0 && t == t1)) {
        t1 = t;
        f1 = u_plane_face[i];
      }
    } else if (num < 0.0) {
      return h;  // parallel to the plane and outside it
    }
    if (t0 > t1) return h;
  }
  h.hit = true;
  h.t_in = float(t0);
  h.t_out = float(t1);
  h.face_in = f0;
  h.face_out = f1;
  h.normal = f0 >= 0 ? n0 : -normalize(D);  // segment starting inside: no entry face
  if (!WANT_PARAMS) return h;  // PNG renders do not read the parameter channels
  if (f0 >= 0) h.uvw_in = face_uvw(f0, planes_invert(solid, f0, P + h.t_in * D, h.iterations));
  if (f1 >= 0) h.uvw_out = face_uvw(f1, planes_invert(solid, f1, P + h.t_out * D, h.iterations));
  return h;
}

vec3 method_normal(int solid, vec3 P, vec3 Q, Hit h, vec3 basis_i, vec3 basis_j, vec3 basis_k) {
  return h.normal;
}

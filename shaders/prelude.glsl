#version 450 core
// tpps fragment program, part 1 of 4: the interface every method shares.
// Assembled as prelude + generated solids + one method + main (renderer/shader_codegen.cpp).
// A method file defines:
//   Hit method_intersect(int solid, vec3 P, vec3 Q, vec2 span)   span: t range inside the
//       solid's bounds (0..1 where the method has no bounds)
//   vec3 method_normal(int solid, vec3 P, vec3 Q, Hit h, vec3 i, vec3 j, vec3 k)

layout(location = 0) out vec4 out_color;   // R, G, B, A (A = coverage)
layout(location = 1) out vec4 out_depth;   // Z (distance from P along the ray), t_in, t_out, solid
layout(location = 2) out vec4 out_normal;  // world normal x, y, z; Newton iterations
layout(location = 3) out vec4 out_entry;   // u, v, w at entry; entry face (0..5, -1 = miss)
layout(location = 4) out vec4 out_exit;    // u, v, w at exit; exit face

uniform int u_mode;            // 0: camera rays; 1: segments read from u_seg_p / u_seg_q
uniform ivec2 u_size;          // target size in pixels
uniform vec3 u_eye;            // camera position (perspective) or image-plane centre (ortho)
uniform vec3 u_forward;        // camera basis: view direction, screen right, screen up
uniform vec3 u_right;
uniform vec3 u_up;
uniform vec2 u_extent;         // half width and half height of the image plane
uniform float u_far;           // segment length
uniform int u_orthographic;    // 1: parallel rays along u_forward
uniform sampler2D u_seg_p;     // intersect mode: P and Q of segment (x, y)
uniform sampler2D u_seg_q;
uniform vec4 u_background;     // colour of pixels whose ray misses every solid
uniform vec3 u_light_dir;      // direction the light travels (normalized)
uniform float u_delta;         // method_options.delta
uniform int u_max_iterations;  // method_options.max_iterations
uniform int u_want_normal;     // 0 skips the normal (intersect mode)
uniform int u_samples;         // rays per pixel: 1, 4, 9 or 16 (stratified n x n)

// What a method reports for one segment and one solid.
struct Hit {
  bool hit;
  float t_in, t_out;       // parameters along P→Q, t ∈ [0, 1]
  int face_in, face_out;   // 0..5 = u=0, u=1, v=0, v=1, w=0, w=1
  vec3 uvw_in, uvw_out;    // solid parameters at entry and exit
  int iterations;          // Newton steps spent on this segment
  vec3 normal;             // outward normal at entry, when the method computes it there
};

Hit no_hit() {
  Hit h;
  h.hit = false;
  h.t_in = 1.0e30;
  h.t_out = -1.0e30;
  h.face_in = -1;
  h.face_out = -1;
  h.uvw_in = vec3(0.0);
  h.uvw_out = vec3(0.0);
  h.iterations = 0;
  h.normal = vec3(0.0);
  return h;
}

// The (u, v, w) of face `face` at free parameters xy (u=const: x=v, y=w; v=const: x=u, y=w;
// w=const: x=u, y=v), as in the paper.
vec3 face_uvw(int face, vec2 xy) {
  float c = float(face & 1);
  if (face < 2) return vec3(c, xy.x, xy.y);
  if (face < 4) return vec3(xy.x, c, xy.y);
  return vec3(xy.x, xy.y, c);
}

// The two columns of dM (dM/du, dM/dv, dM/dw) that belong to the free parameters of `face`.
void face_columns(mat3 dM, int face, out vec3 a, out vec3 b) {
  if (face < 2) {
    a = dM[1];
    b = dM[2];
  } else if (face < 4) {
    a = dM[0];
    b = dM[2];
  } else {
    a = dM[0];
    b = dM[1];
  }
}

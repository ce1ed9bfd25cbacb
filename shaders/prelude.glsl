#version 450 core
// tpps fragment program, part 1 of 4: the interface every method shares.
// Assembled as prelude + generated part (program variant constants, solids) + face_param +
// pixel_ray + one method (+ its shared files) + main (renderer/shader_codegen.cpp); a
// rasterized method (tessellate) brings its own main.
// A method file defines:
//   Hit method_intersect(int solid, vec3 P, vec3 Q, vec2 span)   span: t range inside the
//       solid's bounds (0..1 where the method has no bounds)
//   vec3 method_normal(int solid, vec3 P, vec3 Q, Hit h, vec3 i, vec3 j, vec3 k)

layout(location = LOC_COLOR) out vec4 out_color;   // R, G, B, A (A = coverage)
layout(location = LOC_DEPTH) out vec4 out_depth;   // Z (distance from P along the ray), t_in, t_out, solid
layout(location = LOC_NORMAL) out vec4 out_normal;  // world normal x, y, z; Newton iterations
layout(location = LOC_ENTRY) out vec4 out_entry;   // u, v, w at entry; entry face (0..5, -1 = miss)
layout(location = LOC_EXIT) out vec4 out_exit;    // u, v, w at exit; exit face
layout(location = LOC_MORE0) out vec4 out_more0;   // interval ends: out1, in2, out2, in3 (multi-interval methods)
layout(location = LOC_MORE1) out vec4 out_more1;   // out3, in4, out4, interval count

uniform ivec2 u_size;          // target size in pixels
uniform vec3 u_eye;            // camera position (perspective) or image-plane centre (ortho)
uniform vec3 u_forward;        // camera basis: view direction, screen right, screen up
uniform vec3 u_right;
uniform vec3 u_up;
uniform vec2 u_extent;         // half width and half height of the image plane
uniform float u_far;           // segment length
uniform float u_length_unit;   // world length of one program unit (renderer/render_plan.cpp): Z = t·|Q − P|·this
uniform sampler2D u_seg_p;     // intersect mode: P and Q of segment (x, y)
uniform sampler2D u_seg_q;
uniform vec4 u_background;     // colour of pixels whose ray misses every solid
uniform vec3 u_light_dir;      // direction the light travels (normalized)
uniform float u_delta;         // method_options.delta
uniform int u_max_iterations;  // method_options.max_iterations
uniform int u_march_steps;     // method_options.steps (march)

// What a method reports for one segment and one solid.
struct Hit {
  bool hit;
  float t_in, t_out;       // parameters along P→Q, t ∈ [0, 1]
  int face_in, face_out;   // 0..5 = u=0, u=1, v=0, v=1, w=0, w=1
  vec3 uvw_in, uvw_out;    // solid parameters at entry and exit
  int iterations;          // Newton steps spent on this segment
  vec3 normal;             // outward normal at entry, when the method computes it there
  int count;               // intervals along the segment (1 for convex methods)
  vec4 more[2];            // interval ends beyond the first entry (see hit_add_interval)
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
  h.count = 0;
  h.more[0] = vec4(-1.0);
  h.more[1] = vec4(-1.0);
  return h;
}

// Appends the interval [a, b] (in increasing t): the first sets the entry, every one the
// exit. Endpoints after the first entry are kept in more[] as a flat list:
// out1, in2, out2, in3, out3, in4, out4, (count, written by main).
void hit_set_more(inout Hit h, int index, float value) {
  h.more[index / 4][index % 4] = value;
}

void hit_add_interval(inout Hit h, float a, float b, int face_a, int face_b, vec3 uvw_a, vec3 uvw_b,
                      vec3 normal_a) {
  int k = h.count;
  if (k == 0) {
    h.hit = true;
    h.t_in = a;
    h.face_in = face_a;
    h.uvw_in = uvw_a;
    h.normal = normal_a;
    hit_set_more(h, 0, b);
  } else if (k <= 3) {
    hit_set_more(h, 2 * k - 1, a);
    hit_set_more(h, 2 * k, b);
  }
  h.count = k + 1;
  h.t_out = b;
  h.face_out = face_b;
  h.uvw_out = uvw_b;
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

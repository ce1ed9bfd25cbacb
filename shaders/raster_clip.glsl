// tpps: the camera of the rasterized methods' vertex programs (tessellate.vert.glsl,
// raster_newton.vert.glsl), included between face_param.glsl and the method's file
// (shader_codegen.cpp vertex_program). The same uniforms as prelude.glsl.

uniform vec3 u_eye;
uniform vec3 u_forward;
uniform vec3 u_right;
uniform vec3 u_up;
uniform vec2 u_extent;
// The solid this draw rasterizes: the driver draws one solid at a time (so that the exit pass
// keeps to the solid the entry pass found: renderer/gl/driver_passes.cpp draw_rasterized).
uniform int u_solid;

// The clip space of the pixel rays (api.md "Pixel rays"): x and y are the image-plane
// coordinates over their half extents, w the distance along the view axis (1 when
// orthographic). z stays 0 because the fragment stage writes the ray parameter t as the
// depth; -w <= 0 <= w then clips exactly what lies behind the eye.
vec4 clip_of(vec3 world) {
  vec3 rel = world - u_eye;
  float w = ORTHOGRAPHIC ? 1.0 : dot(rel, u_forward);
  return vec4(dot(rel, u_right) / u_extent.x, dot(rel, u_up) / u_extent.y, 0.0, w);
}

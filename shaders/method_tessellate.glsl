// tpps fragment program of the tessellate baseline: what a user would do instead of ray
// casting. The triangles of tessellate.vert.glsl are rasterized twice with a depth test on
// the ray parameter t: the nearest surface (colour, entry, normal) with GL_LESS, then the
// farthest (exit) with GL_GREATER; the driver masks what each pass may write
// (renderer/gl/driver_passes.cpp). Replaces main.glsl: there is no per-pixel solver here.

in vec3 v_world;
in vec3 v_uvw;
flat in int v_solid;
flat in int v_face;

void main() {
  vec3 P, Q;
  fragment_segment(vec2(0.5), P, Q);
  vec3 D = Q - P;
  // The triangle's own normal (flat shading, as an exported mesh has), toward the eye;
  // derivatives before the discard, while the quad is still whole.
  vec3 across = cross(dFdx(v_world), dFdy(v_world));
  float t = dot(v_world - P, D) / dot(D, D);
  if (t < 0.0 || t > 1.0) discard;
  gl_FragDepth = t;
  vec3 normal = dot(across, across) > 0.0 ? normalize(across) : -normalize(D);
  if (dot(normal, D) > 0.0) normal = -normal;
  float lambert = max(dot(normal, -u_light_dir), 0.0);
  out_color = color_output(vec4(solid_color(v_solid) * (0.15 + 0.85 * lambert), 1.0));
  if (WRITE_DATA) {
    out_depth = vec4(t * length(D) * u_length_unit, t, t, float(v_solid));  // .z (t_out) from the second pass
    out_normal = vec4(normal, 0.0);
    out_entry = vec4(v_uvw, float(v_face));
    out_exit = vec4(v_uvw, float(v_face));
  }
  if (WRITE_INTERVALS) {
    out_more0 = vec4(t, -1.0, -1.0, -1.0);  // .x (out1) from the second pass
    out_more1 = vec4(-1.0, -1.0, -1.0, 1.0);
  }
}

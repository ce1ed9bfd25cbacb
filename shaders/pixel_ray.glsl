// tpps fragment program: the segment P→Q of this fragment (ray methods and tessellate alike).

float positive_infinity() { return uintBitsToFloat(0x7f800000u); }

// The segment through sub-pixel position `sub` (0..1 in both axes, 0.5 = the centre) of this
// fragment's pixel (api.md "Pixel rays"), or the segment stored at this texel (intersect mode).
void fragment_segment(vec2 sub, out vec3 P, out vec3 Q) {
  if (SEGMENT_MODE) {
    ivec2 texel = ivec2(gl_FragCoord.xy);
    P = texelFetch(u_seg_p, texel, 0).xyz;
    Q = texelFetch(u_seg_q, texel, 0).xyz;
    return;
  }
  // gl_FragCoord has its origin at the bottom left; image rows count from the top.
  vec2 image_xy = vec2(floor(gl_FragCoord.x), float(u_size.y - 1) - floor(gl_FragCoord.y)) + sub;
  float sx = (2.0 * image_xy.x / float(u_size.x) - 1.0) * u_extent.x;
  float sy = (1.0 - 2.0 * image_xy.y / float(u_size.y)) * u_extent.y;
  if (ORTHOGRAPHIC) {
    P = u_eye + sx * u_right + sy * u_up;
    Q = P + u_forward * u_far;
  } else {
    P = u_eye;
    Q = u_eye + normalize(u_forward + sx * u_right + sy * u_up) * u_far;
  }
}


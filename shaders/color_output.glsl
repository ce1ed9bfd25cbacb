// tpps fragment program: the value stored in out_color. A PNG draw (COLOR_UNORM8) renders
// into an 8-bit target: the byte is rounded here exactly as encode_png rounds a float
// (non-finite -> 0, clamp to [0, 1], round(c * 255) half away from zero), so k / 255 reaches
// the target and its conversion gives k back whatever rounding the GL uses.
vec4 color_output(vec4 c) {
  if (!COLOR_UNORM8) return c;
  vec4 r;
  for (int i = 0; i < 4; ++i) {
    float v = (isnan(c[i]) || isinf(c[i])) ? 0.0 : clamp(c[i], 0.0, 1.0);
    float x = v * 255.0;
    float k = floor(x);
    r[i] = (x - k >= 0.5 ? k + 1.0 : k) / 255.0;
  }
  return r;
}

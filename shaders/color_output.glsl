// tpps fragment program: the value stored in out_color.
// A PNG draw (COLOR_UNORM8) renders into an 8-bit target: the byte is rounded here exactly
// as encode_png rounds a float (non-finite -> 0, clamp to [0, 1], round(c * 255) half away
// from zero), so k / 255 reaches the target and its conversion gives k back whatever
// rounding the GL uses.
// An EXR draw (COLOR_HALF) renders into a half-float target, which llvmpipe fills by
// truncation: the value is rounded here to the nearest half (ties to even, as a CPU
// float-to-half conversion does), so the target's conversion is exact.
float nearest_half(float v) {
  if (isnan(v) || isinf(v) || v == 0.0) return v;
  if (abs(v) < 6.103515625e-05) return roundEven(v * 16777216.0) / 16777216.0;  // half subnormals: steps of 2^-24
  int e;
  float m = frexp(v, e);                      // v = m * 2^e, 0.5 <= |m| < 1
  return ldexp(roundEven(m * 2048.0) / 2048.0, e);  // 11 significant bits
}

vec4 color_output(vec4 c) {
  if (COLOR_HALF) return vec4(nearest_half(c.r), nearest_half(c.g), nearest_half(c.b), nearest_half(c.a));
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

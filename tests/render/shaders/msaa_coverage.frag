#version 460
// The MSAA plumbing test's colour (msaa_test.cpp): red where covered, and in green and blue the
// squared fraction of gl_FragCoord: the pixel centre's (0.25) when shaded once per pixel, each
// sample's own position's when shaded per sample (their mean over the standard 4x positions:
// 0.328).
layout(location = 0) out vec4 out_color;

void main() {
  vec2 f = fract(gl_FragCoord.xy);
  out_color = vec4(1.0, f * f, 1.0);
}

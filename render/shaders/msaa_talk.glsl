// The talk's MSAA lighting (MsaaLighting::talk): the main of the _mst variants, after the
// light's light_texel(). The shader runs once per pixel and lights each of the pixel's samples
// that passed the light's depth and stencil tests (post_depth_coverage: gl_SampleMaskIn after
// them), each its own G-buffer texel at its own position with its share of the shadow taps
// (gbuffer_fetch.glsl), and writes their mean to those samples: resolved, the same sum as
// lighting each sample on its own, but for RT0's rounding of the mean. The wrapper enables
// GL_ARB_post_depth_coverage.
layout(early_fragment_tests, post_depth_coverage) in;

void main() {
  const ivec2 pixel = ivec2(gl_FragCoord.xy);
  const int count = textureSamples(u_depth);
  vec4 sum = vec4(0.0);
  int covered = 0;
  for (int s = 0; s < count; ++s) {
    if ((gl_SampleMaskIn[0] & (1 << s)) == 0) continue;
    gbuffer_sample = s;
    ++covered;
    vec4 light;
    if (light_texel(pixel, light)) sum += light;
  }
  if (covered == 0) discard;
  out_light = sum / float(covered);
}

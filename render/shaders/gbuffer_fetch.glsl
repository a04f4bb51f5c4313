// How a shader reads a G-buffer target (or the depth) at an integer pixel, where that texel
// lies on screen (gbuffer_frag_coord(), for rebuilding positions) and which shadow taps are its
// own (gbuffer_first_tap(): an edge sample's share of the kernel, local_light_main.glsl):
//   (neither define)    the 1x G-buffer: the one texel, at gl_FragCoord
//   HALOGEN_MSAA        the multisampled G-buffer per sample (the _ms variants): the sample
//                       being shaded (gl_SampleID makes the shader run per sample, gl_FragCoord
//                       at the sample)
//   HALOGEN_MSAA_PIXEL  the multisampled G-buffer once per pixel (the _msp variants, for pixels
//                       whose samples agree): sample 0's normal and material, and the mean of
//                       the samples' depths at the pixel centre (gbuffer_depth(): for the one
//                       surface they agree on, its depth at the centre, which the standard
//                       sample locations average to; lit there, a pixel is lit as at one sample,
//                       where sample 0's own position, a quarter pixel off, would err to first order)
//   HALOGEN_MSAA_LOOP   the multisampled G-buffer, the shader looping over the samples itself
//                       (the talk's _mst variants, MsaaLighting::talk; the tiled compute's _ms):
//                       the loop's sample (gbuffer_sample), at its position
#ifndef HALOGEN_GBUFFER_FETCH_GLSL
#define HALOGEN_GBUFFER_FETCH_GLSL
#if defined(HALOGEN_MSAA) || defined(HALOGEN_MSAA_PIXEL) || defined(HALOGEN_MSAA_LOOP)
#define gbuffer_sampler sampler2DMS
#endif
#if defined(HALOGEN_MSAA_LOOP)
// Sample s's offset from the pixel centre in a pixel of `count` samples: Vulkan's standard
// sample locations (DeviceInfo::sample_counts are 1, 2, 4 or 8 where they are used; other
// counts read at the centre).
vec2 gbuffer_sample_offset(int count, int s) {
  const vec2 two[2] = vec2[](vec2(0.75, 0.75), vec2(0.25, 0.25));
  const vec2 four[4] = vec2[](vec2(0.375, 0.125), vec2(0.875, 0.375), vec2(0.125, 0.625), vec2(0.625, 0.875));
  const vec2 eight[8] = vec2[](vec2(0.5625, 0.3125), vec2(0.4375, 0.6875), vec2(0.8125, 0.5625), vec2(0.3125, 0.1875),
                               vec2(0.1875, 0.8125), vec2(0.0625, 0.4375), vec2(0.6875, 0.9375), vec2(0.9375, 0.0625));
  vec2 at = vec2(0.5);
  if (count == 2) at = two[s];
  if (count == 4) at = four[s];
  if (count == 8) at = eight[s];
  return at - 0.5;
}
#endif
#if defined(HALOGEN_MSAA)
#define gbuffer_fetch(target, pixel) texelFetch(target, pixel, gl_SampleID)
#define gbuffer_depth(pixel) texelFetch(u_depth, pixel, gl_SampleID).r
#define gbuffer_frag_coord() gl_FragCoord.xy
#define gbuffer_first_tap() gl_SampleID
#elif defined(HALOGEN_MSAA_PIXEL)
#define gbuffer_fetch(target, pixel) texelFetch(target, pixel, 0)
#define gbuffer_depth(pixel) gbuffer_mean_depth(pixel)  // gbuffer_set.glsl
#define gbuffer_frag_coord() gl_FragCoord.xy
#elif defined(HALOGEN_MSAA_LOOP)
int gbuffer_sample = 0;  // the sample the loop is lighting
#define gbuffer_fetch(target, pixel) texelFetch(target, pixel, gbuffer_sample)
#define gbuffer_depth(pixel) texelFetch(u_depth, pixel, gbuffer_sample).r
#define gbuffer_frag_coord() (gl_FragCoord.xy + gbuffer_sample_offset(textureSamples(u_depth), gbuffer_sample))
#define gbuffer_first_tap() gbuffer_sample
#else
#define gbuffer_sampler sampler2D
#define gbuffer_fetch(target, pixel) texelFetch(target, pixel, 0)
#define gbuffer_depth(pixel) texelFetch(u_depth, pixel, 0).r
#define gbuffer_frag_coord() gl_FragCoord.xy
#endif
#endif

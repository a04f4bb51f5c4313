// How a shader reads a G-buffer target (or the depth) at an integer pixel, and where that texel
// lies on screen (gbuffer_frag_coord(), for rebuilding positions):
//   (neither define)    the 1x G-buffer: the one texel, at gl_FragCoord
//   HALOGEN_MSAA        the multisampled G-buffer per sample (the _ms variants): the sample
//                       being shaded (gl_SampleID makes the shader run per sample, gl_FragCoord
//                       at the sample)
//   HALOGEN_MSAA_PIXEL  the multisampled G-buffer once per pixel (the _msp variants, for pixels
//                       whose samples agree): sample 0, at sample 0's position (the view's
//                       options.zw: its offset from the pixel centre)
#ifndef HALOGEN_GBUFFER_FETCH_GLSL
#define HALOGEN_GBUFFER_FETCH_GLSL
#if defined(HALOGEN_MSAA)
#define gbuffer_sampler sampler2DMS
#define gbuffer_fetch(target, pixel) texelFetch(target, pixel, gl_SampleID)
#define gbuffer_frag_coord() gl_FragCoord.xy
#elif defined(HALOGEN_MSAA_PIXEL)
#define gbuffer_sampler sampler2DMS
#define gbuffer_fetch(target, pixel) texelFetch(target, pixel, 0)
#define gbuffer_frag_coord() (gl_FragCoord.xy + u_view.options.zw)
#else
#define gbuffer_sampler sampler2D
#define gbuffer_fetch(target, pixel) texelFetch(target, pixel, 0)
#define gbuffer_frag_coord() gl_FragCoord.xy
#endif
#endif

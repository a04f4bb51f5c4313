// Post-processing as plain data (FrameDescription::post, issue 23; docs/RENDERING.md "Post-
// processing"): exposure and the tone curve, bloom, colour correction (a near and a far set of
// curves blended by depth, baked into 3D LUTs every frame), film grain and motion blur. Level
// files fill it (scene_description.cpp, "post"), extraction copies it into the frame and runs
// the LUT bake as a job (gameplay/extraction.cpp), the backend's post passes read it
// (render/src/passes/post_pass.*). Everything off (the defaults) leaves the frame exactly as it
// was: the output pass decodes RT0 and clamps at 1, and no post pass is recorded.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace halogen::render {

// How linear HDR light (after exposure) becomes display light in [0, 1] (post_encoding.h has
// the formulas, shared with the shader).
enum class ToneCurve : uint8_t {
  clamp,     // min(x, 1): what the output pass does without post-processing
  reinhard,  // extended Reinhard per channel: x (1 + x / W^2) / (1 + x), W (white) maps to 1
  aces,      // Narkowicz's fit of the ACES filmic curve (2015), per channel
};
const char* tone_curve_name(ToneCurve curve);
// "clamp", "reinhard" or "aces"; throws render::Error naming `where` otherwise.
ToneCurve parse_tone_curve(const std::string& name, const std::string& where);

// Bright pixels bleeding into their surroundings: the HDR image above `threshold` (soft knee of
// `knee`), down-sampled through `levels` half-size images and added back up, then added to
// the frame with `intensity` before the tone curve.
struct Bloom {
  bool enabled = false;
  float threshold = 1.0f;  // HDR (after exposure): the talk's [0..2] leaves [1..2] to bloom
  float knee = 0.5f;       // the soft threshold's width
  float intensity = 0.3f;
  uint32_t levels = 5;  // 1..kMaxBloomLevels: the first is half the frame's size
};
constexpr uint32_t kMaxBloomLevels = 6;

// One set of colour-correction curves (the talk's "separate curves for shadows, mid-tones,
// highlight colors, contrast and brightness"), applied per channel to display-encoded (sRGB)
// values v in [0, 1] (grade_channel in post_encoding.h):
//   lifted = highlights * (v + shadows * (1 - v))   shadows lift the dark end, highlights scale the top
//   curved = lifted ^ (1 / midtones)                 midtones bend the middle (gamma)
//   out    = (curved - 0.5) * contrast + 0.5 + brightness, clamped to [0, 1]
// The defaults are the identity.
struct ColorGrade {
  glm::vec3 shadows{0.0f};     // lift, per channel, -1..1
  glm::vec3 midtones{1.0f};    // gamma, per channel, 0.1..10
  glm::vec3 highlights{1.0f};  // gain, per channel, 0..4
  float contrast = 1.0f;       // 0..4, around 0.5
  float brightness = 0.0f;     // -1..1, added
};
bool is_identity(const ColorGrade& g);

// Depth-dependent colour correction: `near` up to view depth `near_depth` (metres), `far` from
// `far_depth`, the two LUTs' results blended linearly in between. Every frame a job bakes each
// set into a lut_size^3 LUT (bake_color_lut) into near_lut / far_lut; the post pass applies
// them with the depth blend.
struct ColorCorrection {
  bool enabled = false;
  ColorGrade near_grade;
  ColorGrade far_grade;
  float near_depth = 5.0f;
  float far_depth = 40.0f;
  uint32_t lut_size = 32;  // kMinLutSize..kMaxLutSize
  // Baked for this frame (extraction's job, or bake_color_luts): lut_size^3 RGBA8 texels each,
  // red fastest, then green, then blue; empty when not enabled.
  std::vector<uint32_t> near_lut;
  std::vector<uint32_t> far_lut;
};
constexpr uint32_t kMinLutSize = 2;
constexpr uint32_t kMaxLutSize = 64;

// Film grain: display-space noise of amplitude `intensity`, a hash of the pixel and
// PostProcess::frame_index, so a frame's grain depends only on which frame it is (replays
// reproduce it bit for bit, any worker count).
struct FilmGrain {
  bool enabled = false;
  float intensity = 0.03f;  // peak-to-peak in display units (0..0.5)
};

// Image-based motion blur from the G-buffer's motion vectors (McGuire et al. 2012): per 16x16
// tile the longest motion, per tile the longest of its 3x3 neighbours', and a depth-aware gather
// along it where that exceeds `threshold_px`; a frame in which nothing moves records none of it.
struct MotionBlur {
  bool enabled = false;
  float shutter = 0.5f;       // fraction of the frame's motion blurred (the blur reaches half each way)
  float threshold_px = 0.5f;  // half-velocity (pixels) below which a tile's neighbourhood is left sharp
};

// Depth of field from depth: a pixel's circle of confusion grows from 0 at the edges of the
// in-focus band [focus_distance - focus_range / 2, focus_distance + focus_range / 2] (view
// metres) to max_radius_px over `transition` metres nearer or farther; a half-size gather blurs
// by it and the post pass blends the blur in by the pixel's own CoC. A band covering the frame's
// whole visible depth records nothing.
struct DepthOfField {
  bool enabled = false;
  float focus_distance = 5.0f;
  float focus_range = 2.0f;
  float transition = 4.0f;
  float max_radius_px = 8.0f;  // full-size pixels, 1..32
};

// Internal lens reflections from bright pixels: `ghosts` images of the bloom's bright, blurred
// first level mirrored through the screen's centre at `ghost_spacing` steps (fainter towards the
// edges), and a halo: the bright image seen through a ring of `halo_radius` (screen heights)
// around the centre. They run on the bloom's passes (recorded for either effect).
struct LensReflections {
  bool enabled = false;
  float intensity = 0.05f;       // the ghosts' strength
  uint32_t ghosts = 4;           // 1..8
  float ghost_spacing = 0.35f;   // along the line through the centre, in screen fractions
  float halo_radius = 0.45f;     // 0..1
  float halo_intensity = 0.03f;
};

struct PostProcess {
  float exposure = 1.0f;  // multiplies the linear HDR light before bloom's threshold and the curve
  ToneCurve tone = ToneCurve::clamp;
  float white = 2.0f;  // reinhard: the HDR value shown as white (2: the talk's accumulation top)
  Bloom bloom;
  ColorCorrection color;
  FilmGrain grain;
  MotionBlur motion_blur;
  DepthOfField dof;
  LensReflections lens;
  // Which frame this is (the sandbox's display frame count): seeds the grain.
  uint64_t frame_index = 0;
};

// Whether any post effect changes the image: false leaves the frame to the output pass alone.
bool post_active(const PostProcess& p);
// Throws render::Error naming `where` and the field for a value out of range or not finite.
void validate_post(const PostProcess& p, const std::string& where);

// Bakes `g` into a size^3 RGBA8 LUT (layout as ColorCorrection::near_lut), the blue slices
// [first_slice, last_slice) only (a job's share); the LUT must hold size^3 texels.
void bake_color_lut(const ColorGrade& g, uint32_t size, uint32_t first_slice, uint32_t last_slice, uint32_t* lut);
// Both LUTs of `c`, sized and baked here, on this thread (tests, benches, frames built by hand).
void bake_color_luts(ColorCorrection& c);
// The LUT read as the post pass reads it: trilinear between texel centres, `encoded` in [0, 1]^3.
glm::vec3 sample_color_lut(const std::vector<uint32_t>& lut, uint32_t size, glm::vec3 encoded);
// The curves applied analytically (what the LUT approximates).
glm::vec3 apply_color_grade(const ColorGrade& g, glm::vec3 encoded);

}  // namespace halogen::render

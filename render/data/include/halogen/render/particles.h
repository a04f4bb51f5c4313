// Particles as the renderer draws them (issue 22): camera-facing quads whose four vertices the
// extraction jobs generated and lit, as plain data in FrameDescription. The talk's forward pass
// has "a per-vertex lighting version for particles": every corner is lit here, on the CPU, by
// its emitter's four lights (pick_transparent_lights at the emitter's bounds), the first sun
// unshadowed and the ambient term (with probes, the emitter's IBL: particle_ibl_corners), so the particle pass's shaders only sample the atlas, fade
// against the depth behind (soft edges) and blend. Extraction's jobs call these per particle;
// tests call them directly.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "halogen/render/frame.h"
#include "halogen/render/host_image.h"
#include "halogen/render/sh.h"

namespace halogen::render {

// ParticleVertex and ParticleBatch, what FrameDescription holds, are in frame.h.

// The particle atlas (make_particle_atlas): kParticleSprites square frames in one row.
enum class ParticleSprite : uint8_t {
  soft,   // a round puff, smooth to its edge
  smoke,  // a puff broken up by noise
  spark,  // a small, hot core
  flash,  // a core with six rays (muzzle flashes)
};
constexpr uint32_t kParticleSprites = 4;
constexpr uint32_t kParticleSpriteSize = 64;  // texels per side of one frame

// What a lit particle receives at `p` (frame space): `base` (the ambient term plus the sun's
// light, unshadowed, times the emitter's exposure to it) and each of `picked` (indices into
// `lights`, kNoLight ending the list) with its attenuation and spot cone as the lighting passes
// compute them, without a cosine term: a particle is lit as a small volume, alike from every
// side.
glm::vec3 particle_light(std::span<const LocalLight> lights, const std::array<uint32_t, kTransparentLights>& picked,
                         const glm::vec3& base, const glm::vec3& p);

// The same light, prepared once per emitter for its corners: the picked lights' values as the
// lighting passes take them (radius at least 1e-4, a spot's axis normalised, its cosines).
struct ParticleLights {
  glm::vec3 base{0.0f};
  uint32_t count = 0;
  std::array<glm::vec3, kTransparentLights> position{}, color{}, axis{};
  std::array<float, kTransparentLights> inv_radius2{}, cos_outer{}, cos_inner{};
  std::array<bool, kTransparentLights> spot{};
};
ParticleLights prepare_particle_lights(std::span<const LocalLight> lights,
                                       const std::array<uint32_t, kTransparentLights>& picked, const glm::vec3& base);
// particle_light at `p` from prepared lights (the same value, without the per-call set-up).
glm::vec3 particle_light(const ParticleLights& lights, const glm::vec3& p);

// A lit emitter's image-based light (issue 21's probes) at its quads' corners, in
// particle_corners' order: of the probes' world-space blend `sh` at the emitter, its constant and
// linear bands, per corner their cosine-weighted mean (sh_cosine_mean) around the outward
// direction of the corner from the quad's centre (normalised +-right +-up). That is the light
// on a sphere's silhouette there, so the quad shades from floor bounce to sky like a puff of
// smoke, while its centre (the corners' mean) takes the constant term, the light's mean over
// all directions: a small volume lit alike from every side, as the local lights are. A
// constant environment (sh_constant(c)) gives c at every corner, the ambient term it stands for.
std::array<glm::vec3, 4> particle_ibl_corners(const Sh9& sh, const glm::vec3& right, const glm::vec3& up);

// The four corners of one particle: the square of side `size` around `centre`, spanned by the
// view's unit `right` and `up` (frame space), in the order (-,-) (+,-) (-,+) (+,+), with the
// atlas frame `sprite`'s corners as their uv and `premultiplied[k]` (half-packed) as corner k's
// colour.
// The corners write_particle_quad places, in its order (extraction lights them first).
std::array<glm::vec3, 4> particle_corners(const glm::vec3& centre, float size, const glm::vec3& right, const glm::vec3& up);
// The four vertices of a quad whose corners are already placed (particle_corners).
void write_particle_corners(ParticleVertex* out, const std::array<glm::vec3, 4>& corners, uint32_t sprite,
                            const std::array<glm::vec4, 4>& premultiplied);
void write_particle_quad(ParticleVertex* out, const glm::vec3& centre, float size, const glm::vec3& right,
                         const glm::vec3& up, uint32_t sprite, const std::array<glm::vec4, 4>& premultiplied);
// ParticleVertex::color of a premultiplied colour and coverage.
std::array<uint32_t, 2> pack_particle_color(const glm::vec4& premultiplied);
// The index pattern of `quads` quads (two triangles each, counter-clockwise from the front).
void append_particle_indices(std::vector<uint32_t>& out, uint32_t first_quad, uint32_t quads);

// The atlas: kParticleSprites frames of kParticleSpriteSize^2 texels in a row, RGBA8 (rgb the
// tint, white but for the flash's warm core; a the coverage), each zero on its border so its
// mip levels never bleed into a neighbour. Procedural and deterministic.
HostImage make_particle_atlas();

}  // namespace halogen::render

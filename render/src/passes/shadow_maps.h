// ShadowMaps: depth-only rendering of shadow casters ("Max 1024x1024xD16 shadow map", "reused
// for all lights"). Owns the local lights' one D16 map (a spot fills it, a point light's six
// faces take a 3x2 grid), the shadow pipeline with its depth bias, and one buffer of
// object -> light clip matrices for every shadow draw of the frame: the local lights' lists,
// then the sun's cascades (SunShadowPass renders those with render_list below).
#pragma once

#include "passes/core.h"

namespace halogen::render {

class ShadowMaps {
 public:
  explicit ShadowMaps(Core& core);

  // The local map at the size the settings ask for (a new size waits for the device: the
  // frames in flight sample the old map).
  void ensure_size(const RendererSettings& settings);
  // Per frame: every shadow draw's matrix (lists, then cascades), each list's ShadowData (fade
  // strength and normal offset of its light, from core.frame.lights).
  void write(const FrameDescription& frame, const RendererSettings& settings);
  // A depth-only pass into `map`, cleared, with the shadow pipeline, its bias and the scene's
  // buffers bound (the map in DEPTH_ATTACHMENT_OPTIMAL); end_pass() ends it.
  void begin_pass(VkCommandBuffer cmd, const Image& map) const;
  static void end_pass(VkCommandBuffer cmd) { vkCmdEndRendering(cmd); }
  // Draws `parts` into the current pass with their matrices from `first_draw` on; `bound` is
  // Core::bind_part_vertices' (0 after begin_pass).
  void draw(VkCommandBuffer cmd, const std::vector<DrawPart>& parts, uint32_t first_draw, int& bound) const;
  // Renders shadow list `list` into the local map, whose layout it changes and restores
  // (SHADER_READ_ONLY before and after: it interrupts the lighting pass), under `predicate`
  // (conditional rendering, null: unconditionally) so that a light that lit nothing costs no
  // shadow draws. With RendererSettings::shadow_cache a list whose map is kept (list_key) is
  // copied from it instead; one that is not is rendered unconditionally and kept.
  void render_list(VkCommandBuffer cmd, int32_t list, const VkConditionalRenderingBeginInfoEXT* predicate);
  // A size x size D16 map, left in SHADER_READ_ONLY (so the lighting set is valid in frames
  // without shadows).
  Image make_map(uint32_t size, VkImageUsageFlags extra_usage) const;

  uint32_t cascade_first_draw(uint32_t cascade) const { return cascade_first_draw_[cascade]; }
  const Image& map() const { return map_; }

  // Kept local maps (RendererSettings::shadow_cache).
  static constexpr std::size_t kShadowCacheSlots = 4;

 private:
  // What a shadow list's map depends on: the list's ShadowList::cache_key (its light and
  // casters; 0: not to be kept), the scene and the bias. (A new map size empties kept_.)
  struct MapKey {
    uint64_t list = 0;
    uint64_t scene = 0;
    float bias_constant = 0.0f;
    float bias_slope = 0.0f;
    bool operator==(const MapKey&) const = default;
  };
  MapKey list_key(int32_t list) const;
  // Renders list `list` into map_ (render_list without the cache).
  void render_into_map(VkCommandBuffer cmd, int32_t list, const VkConditionalRenderingBeginInfoEXT* predicate);
  // Copies between map_ and a kept map; both rest in SHADER_READ_ONLY before and after.
  void copy_map(VkCommandBuffer cmd, const Image& from, const Image& to);

  Core& core_;
  OwnedPipeline pipeline_;
  Image map_;
  uint32_t size_ = kShadowSize;
  // Kept maps (made up front, at the map's size): the least recently used is replaced. Shared by
  // the frames in flight: a kept map is written only on a miss, after every earlier frame's
  // reads in queue order (the copies' barriers).
  struct KeptMap {
    Image image;
    MapKey key;  // key.list 0: empty
    uint64_t used = 0;
  };
  std::array<KeptMap, kShadowCacheSlots> kept_;
  uint64_t clock_ = 0;
  struct PerFrameData {
    VkDescriptorSet frame_set = VK_NULL_HANDLE;  // set 0 of the shadow pass: the draw matrices
    Buffer draw_buffer;  // mat4 object -> light clip per shadow draw
    std::size_t draw_capacity = 0;
    Buffer data_buffer;  // ShadowData per shadow list (the lighting set's binding 5)
    std::size_t data_capacity = 0;
  };
  PerFrame<PerFrameData> per_frame_{core_.slot};
  std::vector<uint32_t> list_first_draw_;
  std::array<uint32_t, kMaxCascades> cascade_first_draw_{};
  void ensure_capacity(std::size_t draws, std::size_t lists);
  void write_map_descriptor() const;  // into the slot's lighting set
};

}  // namespace halogen::render

// Loaded glTF models kept for reuse within one process: loading a level again (a reload, a
// replay restarted, the scene fuzzer's next input) takes each model whose files are unchanged
// from here instead of decoding it again. Used by load_scene_file() when given one.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "halogen/render/scene_asset.h"

namespace halogen::render {

class ModelCache {
 public:
  // The model at `path` loaded with `options`, as load_gltf() would return it (it throws what
  // load_gltf throws; a refused model is not kept). A kept model is returned again while every
  // file it read (SceneAsset::files_read: the model, its buffers and images) has the size and
  // modification time it had when loaded; a changed, added-over or removed file loads it anew.
  // Safe to call from several threads; two first calls for one model may both load it.
  std::shared_ptr<const SceneAsset> load(const std::string& path, const GltfOptions& options = {});

  std::size_t size() const;
  uint64_t hits() const;
  uint64_t loads() const;
  void clear();

 private:
  struct Stamp {
    std::string path;
    std::uintmax_t size = 0;
    std::filesystem::file_time_type time{};
    bool operator==(const Stamp&) const = default;
  };
  struct Entry {
    std::shared_ptr<const SceneAsset> asset;
    std::vector<Stamp> stamps;
  };
  static std::vector<Stamp> stamps_of(const std::vector<std::string>& files);

  mutable std::mutex mutex_;
  std::map<std::string, Entry> entries_;  // by lenient flag and normalised path
  uint64_t hits_ = 0;
  uint64_t loads_ = 0;
};

}  // namespace halogen::render

// See model_cache.h. A model's key is its normalised absolute path and its strictness; its
// freshness is the size and modification time of every file it read.
#include "halogen/render/model_cache.h"

namespace halogen::render {

std::vector<ModelCache::Stamp> ModelCache::stamps_of(const std::vector<std::string>& files) {
  std::vector<Stamp> stamps;
  stamps.reserve(files.size());
  for (const std::string& f : files) {
    std::error_code ec;
    Stamp s{f, std::filesystem::file_size(f, ec), {}};
    if (ec) s.size = static_cast<std::uintmax_t>(-1);  // gone: never equal to a stamp taken while it existed
    s.time = std::filesystem::last_write_time(f, ec);
    stamps.push_back(std::move(s));
  }
  return stamps;
}

std::shared_ptr<const SceneAsset> ModelCache::load(const std::string& path, const GltfOptions& options) {
  std::error_code ec;
  std::filesystem::path normal = std::filesystem::absolute(path, ec);
  if (ec) normal = path;
  const std::string key = std::string(options.lenient ? "lenient:" : "strict:") + normal.lexically_normal().string();
  {
    std::lock_guard lock(mutex_);
    const auto it = entries_.find(key);
    if (it != entries_.end() && stamps_of(it->second.asset->files_read) == it->second.stamps) {
      ++hits_;
      return it->second.asset;
    }
  }
  // Stamps taken before loading: a file written during the load makes the next call load again.
  auto asset = std::make_shared<SceneAsset>();
  const std::vector<Stamp> before = stamps_of({path});
  *asset = load_gltf(path, options);
  std::vector<Stamp> stamps = stamps_of(asset->files_read);
  if (!stamps.empty() && !before.empty()) stamps.front() = before.front();
  std::lock_guard lock(mutex_);
  ++loads_;
  entries_[key] = Entry{asset, std::move(stamps)};
  return asset;
}

std::size_t ModelCache::size() const {
  std::lock_guard lock(mutex_);
  return entries_.size();
}
uint64_t ModelCache::hits() const {
  std::lock_guard lock(mutex_);
  return hits_;
}
uint64_t ModelCache::loads() const {
  std::lock_guard lock(mutex_);
  return loads_;
}
void ModelCache::clear() {
  std::lock_guard lock(mutex_);
  entries_.clear();
}

}  // namespace halogen::render

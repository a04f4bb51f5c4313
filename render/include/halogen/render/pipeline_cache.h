// PipelineCache: a VkPipelineCache persisted to disk, so a second start does not recompile
// pipelines (on lavapipe every pipeline is an LLVM compile). One file per device, named by the
// device's pipelineCacheUUID; a file written by another device or driver is ignored (header
// checked here, as the spec asks drivers to do too). Saved on destruction and by save().
#pragma once

#include <string>

#include "halogen/render/vk_owned.h"

namespace halogen::render {

class Context;

class PipelineCache {
 public:
  // `folder` empty: in-memory only (nothing read or written).
  PipelineCache(const Context& ctx, std::string folder);
  ~PipelineCache();
  PipelineCache(const PipelineCache&) = delete;
  PipelineCache& operator=(const PipelineCache&) = delete;

  VkPipelineCache handle() const { return cache_; }
  const std::string& path() const { return path_; }
  std::size_t loaded_bytes() const { return loaded_bytes_; }

  // Writes the cache atomically (temp file + rename). Logs, never throws: a cache that cannot
  // be written costs start-up time, not correctness.
  void save() const;

  // $HALOGEN_CACHE_DIR, else $XDG_CACHE_HOME/halogen, else $HOME/.cache/halogen.
  static std::string default_folder();

 private:
  const Context& ctx_;
  std::string path_;
  OwnedPipelineCache cache_;
  std::size_t loaded_bytes_ = 0;
};

}  // namespace halogen::render

// Level hot reload (docs/LEVELS.md "Hot reload"): in window mode the sandbox watches the files a
// level was made from (the level file, the glTF files, buffers and images it read, its scripts,
// decal set and bake files) and, when one changes on disk, loads the level anew into a new Game,
// checks it (one tick: scripts compile and take their first update) and swaps it in with the
// player kept where they stand; a broken edit leaves the running game as it is and the result
// names the file and the problem. Nothing here touches a window or a device, so tests drive it
// headless; app.cpp polls it once per frame, then uploads the new level's geometry. Replays and
// recordings never reload (their level must stay the one they were recorded in).
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "halogen/render/model_cache.h"
#include "halogen/render/scene_asset.h"
#include "halogen/sandbox/game.h"
#include "halogen/spu_jobs/scheduler.h"

namespace halogen::sandbox {

// A file as the watcher last saw it: changed when it appears, disappears, or its size or
// modification time differ (no inotify: a poll every few frames is enough for editing).
struct FileStamp {
  std::string path;
  bool exists = false;
  std::uintmax_t size = 0;
  std::filesystem::file_time_type time{};
  bool operator==(const FileStamp&) const = default;
};
FileStamp stamp_file(const std::string& path);

// The files `level` (loaded from `level_path`) was made from: the level file, every file its
// glTF models and "gltf_level" read (asset.files_read), its scripts, its decal set, its bake
// files, and every file the level file names even when missing (a reload waits for it to
// appear). Sorted, without duplicates.
std::vector<std::string> level_files(const std::string& level_path, const Level& level);

struct ReloadResult {
  enum class Status { unchanged, reloaded, failed };
  Status status = Status::unchanged;
  // reloaded: "level 'x.json' reloaded (changed: a.gltf, b.lua)"; failed: the file and the
  // problem, and that the running level is kept.
  std::string message;
  std::vector<std::string> changed;  // the watched files that changed since the last look
};

struct ReloadOptions {
  float aspect = 16.0f / 9.0f;
  render::GltfOptions gltf;
  uint32_t check_every = 30;  // poll() compares the files' stamps on every Nth call
  bool lightmaps = true;      // false (--lightmaps off): the new level's lightmap bindings dropped
};

class LevelReloader {
 public:
  // Watches the files `game`'s level (loaded from `level_path`) was made from, as they are now.
  LevelReloader(std::string level_path, const Game& game, ReloadOptions options = {});

  // Once per frame, between frames (not inside a job): on every check_every'th call compares
  // the watched files with their stamps and, when one changed, reload()s.
  ReloadResult poll(std::unique_ptr<Game>& game, jobs::JobScheduler& jobs);
  // Loads the level file anew (unchanged glTF files come from the reloader's ModelCache), builds
  // a Game of it, runs one tick (the scripts load and update once) and, when nothing failed,
  // puts it in `game`'s place with what a player expects kept: where they stand and look, their
  // velocity and flashlight, the post-processing override and the extraction settings. On any
  // error (bad JSON, a missing or invalid glTF, a malformed extra, a script that fails to load
  // or run) `game` is left as it was and the result says why. The watched files are stamped
  // again either way, so a broken edit is reported once and the next save is tried afresh.
  ReloadResult reload(std::unique_ptr<Game>& game, jobs::JobScheduler& jobs);

  const std::vector<FileStamp>& watched() const { return stamps_; }
  uint64_t reloads() const { return reloads_; }
  uint64_t failures() const { return failures_; }

 private:
  void stamp(const std::vector<std::string>& files);
  std::vector<std::string> changed_files() const;

  std::string path_;
  ReloadOptions options_;
  render::ModelCache models_;
  std::vector<FileStamp> stamps_;
  uint64_t calls_ = 0;
  uint64_t reloads_ = 0;
  uint64_t failures_ = 0;
};

}  // namespace halogen::sandbox

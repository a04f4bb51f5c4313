// See level_reload.h. Called by app.cpp's window loop once per frame, and by
// tests/sandbox/level_reload_test.cpp.
#include "halogen/sandbox/level_reload.h"

#include <algorithm>
#include <exception>
#include <fstream>
#include <set>
#include <system_error>

#include <nlohmann/json.hpp>

#include "halogen/scripts/script_host.h"

namespace halogen::sandbox {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string normal(const fs::path& p) { return p.lexically_normal().string(); }

// The files the level file names, present or not (best effort: a file that is not JSON names
// nothing, and the reload that reads it reports why).
void named_files(const std::string& level_path, std::set<std::string>& out) {
  std::ifstream in(level_path);
  const json doc = json::parse(in, nullptr, false);
  if (!doc.is_object()) return;
  const fs::path dir = fs::path(level_path).parent_path();
  auto add = [&](const json& j) {
    if (j.is_string()) out.insert(normal(dir / j.get<std::string>()));
  };
  if (doc.contains("models") && doc["models"].is_array())
    for (const json& m : doc["models"])
      if (m.is_object() && m.contains("gltf")) add(m["gltf"]);
  if (doc.contains("gltf_level")) add(doc["gltf_level"].is_object() ? doc["gltf_level"].value("file", json()) : doc["gltf_level"]);
  if (doc.contains("scripts") && doc["scripts"].is_array())
    for (const json& s : doc["scripts"]) add(s);
  for (const char* list : {"models", "boxes", "lights"})
    if (doc.contains(list) && doc[list].is_array())
      for (const json& e : doc[list])
        if (e.is_object() && e.contains("extras") && e["extras"].is_object() && e["extras"].contains("script"))
          add(e["extras"]["script"]);
  if (doc.contains("decals") && doc["decals"].is_object() && doc["decals"].contains("set")) add(doc["decals"]["set"]);
}

// The first script error of the new game's first tick, as one line naming the script.
std::string script_failure(const scripts::ScriptHost& host) {
  const auto errors = host.errors();
  if (errors.empty()) return "";
  const scripts::ScriptError& e = errors.front();
  return "script '" + e.script + "': " + e.hook + " (" + scripts::to_string(e.kind) + "): " + e.message;
}

}  // namespace

FileStamp stamp_file(const std::string& path) {
  FileStamp s;
  s.path = path;
  std::error_code ec;
  s.exists = fs::is_regular_file(path, ec);
  if (!s.exists) return s;
  s.size = fs::file_size(path, ec);
  if (ec) s.size = 0;
  s.time = fs::last_write_time(path, ec);
  return s;
}

std::vector<std::string> level_files(const std::string& level_path, const Level& level) {
  std::set<std::string> files{normal(level_path)};
  for (const std::string& f : level.asset.files_read) files.insert(normal(f));
  for (const ScriptAttachment& s : level.scripts) files.insert(normal(fs::path(level.script_root) / s.path));
  for (const BakeStatus* b : {&level.probe_bake, &level.lightmap_bake})
    if (!b->file.empty()) files.insert(normal(b->file));
  named_files(level_path, files);
  return {files.begin(), files.end()};
}

LevelReloader::LevelReloader(std::string level_path, const Game& game, ReloadOptions options)
    : path_(std::move(level_path)), options_(options) {
  if (options_.check_every == 0) options_.check_every = 1;
  stamp(level_files(path_, game.level()));
}

void LevelReloader::stamp(const std::vector<std::string>& files) {
  stamps_.clear();
  for (const std::string& f : files) stamps_.push_back(stamp_file(f));
}

std::vector<std::string> LevelReloader::changed_files() const {
  std::vector<std::string> changed;
  for (const FileStamp& s : stamps_)
    if (stamp_file(s.path) != s) changed.push_back(s.path);
  return changed;
}

ReloadResult LevelReloader::poll(std::unique_ptr<Game>& game, jobs::JobScheduler& jobs) {
  if (calls_++ % options_.check_every != 0) return {};
  if (changed_files().empty()) return {};
  return reload(game, jobs);
}

ReloadResult LevelReloader::reload(std::unique_ptr<Game>& game, jobs::JobScheduler& jobs) {
  ReloadResult result;
  result.changed = changed_files();
  std::string changed_list;
  for (const std::string& f : result.changed) changed_list += (changed_list.empty() ? "" : ", ") + f;
  std::unique_ptr<Game> fresh;
  std::string failure;
  try {
    Level level = load_level(path_, options_.aspect, options_.gltf, &models_);
    if (!options_.lightmaps) level.lightmap_bindings.clear();  // every object takes the IBL, as at start
    fresh = std::make_unique<Game>(std::move(level), jobs, game ? game->tick_seconds() : gameplay::FixedTimestep::kDefaultTickSeconds);
    const jobs::JobStatus status = jobs.run_main([&] { fresh->tick(); });
    if (!status.ok()) failure = std::string("the first tick failed: ") + status.message;
    if (failure.empty()) failure = script_failure(fresh->scripts());
  } catch (const std::exception& e) {
    failure = e.what();
  }
  if (!failure.empty()) {
    // Watch what the old level was made from and whatever the edited file names now, so the
    // fix (or the file that was missing) triggers the next try.
    std::vector<std::string> files = game ? level_files(path_, game->level()) : std::vector<std::string>{path_};
    std::set<std::string> all(files.begin(), files.end());
    named_files(path_, all);
    stamp({all.begin(), all.end()});
    ++failures_;
    result.status = ReloadResult::Status::failed;
    result.message = "level '" + path_ + "' not reloaded, the running level is kept: " + failure;
    return result;
  }
  if (game) {
    fresh->resume_player(game->player().state());
    fresh->set_extraction_settings(game->extraction_settings());
    fresh->post_override() = game->post_override();
  }
  game = std::move(fresh);
  stamp(level_files(path_, game->level()));
  ++reloads_;
  result.status = ReloadResult::Status::reloaded;
  result.message = "level '" + path_ + "' reloaded" + (changed_list.empty() ? "" : " (changed: " + changed_list + ")");
  return result;
}

}  // namespace halogen::sandbox

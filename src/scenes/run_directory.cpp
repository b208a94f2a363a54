#include "polydem/scenes/run_directory.hpp"

#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "polydem/io/atomic_file.hpp"

namespace polydem {

namespace fs = std::filesystem;

namespace {

nlohmann::json identity_json(const RunIdentity& id) {
  return {{"scene", id.scene},
          {"library", id.library},
          {"stresses", id.stresses},
          {"threads", id.threads},
          {"overrides", id.overrides}};
}

/// run.json as saved; a file from before overrides were recorded has none.
nlohmann::json read_identity_json(const fs::path& path) {
  std::ifstream in(path);
  nlohmann::json saved;
  try {
    in >> saved;
  } catch (const std::exception& e) {
    throw std::invalid_argument(path.string() + ": unreadable (" + e.what() + ")");
  }
  if (!saved.is_object()) throw std::invalid_argument(path.string() + ": unreadable (not a JSON object)");
  if (!saved.contains("overrides")) saved["overrides"] = nlohmann::json::array();
  return saved;
}

}  // namespace

RunIdentity read_run_identity(const std::string& dir) {
  const fs::path p = fs::path(dir) / "checkpoints" / "run.json";
  if (!fs::exists(p)) throw std::invalid_argument(dir + ": no checkpoints to resume from (" + p.string() + ")");
  const nlohmann::json j = read_identity_json(p);
  try {
    RunIdentity id;
    id.scene = j.at("scene").get<std::string>();
    id.library = j.at("library").get<std::string>();
    id.stresses = j.at("stresses").get<std::vector<double>>();
    id.threads = j.value("threads", 1);
    id.overrides = j.at("overrides").get<std::vector<std::string>>();
    return id;
  } catch (const std::exception& e) {
    throw std::invalid_argument(p.string() + ": unreadable (" + e.what() + ")");
  }
}

RunDirectory::RunDirectory(std::string dir, bool force, bool resume) : dir_(std::move(dir)), resume_(resume) {
  if (resume) {
    if (!fs::is_directory(checkpoints()))
      throw std::invalid_argument(dir_.string() + ": no checkpoints to resume from (" + checkpoints().string() + ")");
    return;
  }
  if (fs::exists(dir_ / "summary.json") && !force)
    throw std::invalid_argument(dir_.string() + ": holds the results of an earlier run (summary.json); choose another "
                                "directory or pass --force to replace them");
  if (fs::exists(checkpoints()) && !force)
    throw std::invalid_argument(dir_.string() + ": holds the checkpoints of an unfinished run; continue it with "
                                "--resume or pass --force to start again");
  if (force) fs::remove_all(checkpoints());
  fs::path p = fs::absolute(dir_).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();  // a trailing separator
  for (; !fs::exists(p) && p != p.parent_path(); p = p.parent_path()) created_.push_back(p);
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec || !fs::is_directory(dir_)) {
    std::error_code ignored;
    for (const fs::path& made : created_) fs::remove(made, ignored);  // the parents it did make
    throw std::runtime_error(dir_.string() + ": cannot create the run directory: " + ec.message());
  }
}

RunDirectory::~RunDirectory() {
  if (kept_ || resume_) return;
  std::error_code ec;
  fs::remove_all(checkpoints(), ec);
  for (const fs::path& p : created_) fs::remove(p, ec);  // only when empty
}

void RunDirectory::bind(const RunIdentity& id) {
  const fs::path path = checkpoints() / "run.json";
  const nlohmann::json now = identity_json(id);
  if (resume_) {
    const nlohmann::json saved = read_identity_json(path);
    for (const char* key : {"scene", "library", "stresses", "threads", "overrides"})
      if (saved.value(key, nlohmann::json()) != now[key])
        throw std::invalid_argument(path.string() + ": the checkpoints belong to a run with " + key + " " +
                                    saved.value(key, nlohmann::json()).dump() + ", not " + now[key].dump());
    return;
  }
  fs::create_directories(checkpoints());
  AtomicFile f(path);
  f.stream() << now.dump(2) << "\n";
  f.commit();
}

void RunDirectory::complete() {
  kept_ = true;
  fs::remove_all(checkpoints());
}

}  // namespace polydem

#include "polyshear_study.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <stdexcept>

extern char** environ;

namespace polydem::cli {

namespace fs = std::filesystem;

ProcessLauncher::ProcessLauncher(std::string bin_dir) : bin_dir_(std::move(bin_dir)) {
  for (const char* tool : {"polygen", "polyshear"})
    if (!fs::exists(fs::path(bin_dir_) / tool))
      throw std::runtime_error((fs::path(bin_dir_) / tool).string() + ": not found (the study runs it)");
}

std::vector<std::string> ProcessLauncher::argv(const TradeStudySpec& spec, const StudyStep& step) const {
  std::vector<std::string> a;
  if (step.kind == StudyStep::Kind::library) {
    a = {(fs::path(bin_dir_) / "polygen").string(), "generate", "--gradation", spec.gradation, "-o", step.library,
         "--seed", std::to_string(step.seed), "--no-vtk", "-q", "--threads", "1",
         "--force"};  // replaces an earlier try's report
    for (const auto& [k, v] : step.options.polygen) {
      a.push_back("--" + k);
      a.push_back(v);
    }
    return a;
  }
  std::ostringstream stress;
  stress.precision(17);
  stress << "[" << spec.normal_stress_kpa << "]";
  a = {(fs::path(bin_dir_) / "polyshear").string(), spec.scene, "--library", step.library, "-o", step.run_dir,
       "--force", "-q", "--set", "test.normal_stress_kpa=" + stress.str(),
       "--set", "packing.seed=" + std::to_string(step.seed), "--set", "output.vtk=false"};
  for (const auto& [k, v] : step.options.scene) {
    a.push_back("--set");
    a.push_back(k + "=" + v);
  }
  return a;
}

std::string ProcessLauncher::describe(const TradeStudySpec& spec, const StudyStep& step) const {
  const std::vector<std::string> a = argv(spec, step);
  std::ostringstream os;
  os << fs::path(a[0]).filename().string();
  for (std::size_t i = 1; i < a.size(); ++i) os << " '" << a[i] << "'";
  os << "\n";
  return os.str();
}

std::size_t ProcessLauncher::start(const TradeStudySpec& spec, const StudyStep& step) {
  const std::vector<std::string> a = argv(spec, step);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, step.log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  std::vector<char*> args;
  for (const std::string& s : a) args.push_back(const_cast<char*>(s.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  const auto t = std::chrono::steady_clock::now();
  const int rc = posix_spawn(&pid, a[0].c_str(), &fa, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw std::runtime_error("cannot start " + a[0] + ": " + std::strerror(rc));
  children_[pid] = {t, fs::path(a[0]).filename().string()};
  return static_cast<std::size_t>(pid);
}

StudyStepEnd ProcessLauncher::wait_any() {
  if (children_.empty()) throw std::runtime_error("waiting for the study's runs: none is running");
  for (;;) {
    int status = 0;
    rusage ru{};
    pid_t pid;
    do pid = wait4(-1, &status, 0, &ru);
    while (pid < 0 && errno == EINTR);
    if (pid < 0) throw std::runtime_error(std::string("waiting for the study's runs: ") + std::strerror(errno));
    const auto it = children_.find(pid);
    if (it == children_.end()) continue;  // not one of ours
    StudyStepEnd e;
    e.ticket = static_cast<std::size_t>(pid);
    e.succeeded = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    std::ostringstream how;
    how << it->second.program << " ";
    if (WIFEXITED(status)) how << "exit " << WEXITSTATUS(status);
    else if (WIFSIGNALED(status)) how << "signal " << WTERMSIG(status);
    else how << "status " << status;
    e.how = how.str();
    e.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - it->second.start).count();
    e.cpu_s = ru.ru_utime.tv_sec + 1e-6 * ru.ru_utime.tv_usec + ru.ru_stime.tv_sec + 1e-6 * ru.ru_stime.tv_usec;
    e.peak_rss_mb = ru.ru_maxrss / 1024.0;
    children_.erase(it);
    return e;
  }
}

}  // namespace polydem::cli

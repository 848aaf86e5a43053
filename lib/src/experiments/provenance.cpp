// Provenance of a sweep (provenance.hpp).
#include "provenance.hpp"

#include <sys/utsname.h>
#include <unistd.h>

#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <thread>

#include <Eigen/Core>

#ifndef RIEMBEZ_VERSION
#define RIEMBEZ_VERSION "unknown"
#endif

namespace riembez::experiments::detail {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

/// First line of a command's stdout, "" if it fails.
std::string run_capture(const std::string& command) {
  FILE* p = ::popen(command.c_str(), "r");
  if (!p) return "";
  std::string out;
  char buf[256];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  const int rc = ::pclose(p);
  if (rc != 0) return "";
  return out;
}

std::string first_line(const std::string& s) {
  const auto nl = s.find('\n');
  return nl == std::string::npos ? s : s.substr(0, nl);
}

}  // namespace

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

/// The git commit of the source tree, if it is a git checkout: the library's
/// own source folder when the build says where it is, else the config's.
Json git_info(const SweepConfig& config) {
#ifdef RIEMBEZ_SOURCE_DIR
  const std::string dir = RIEMBEZ_SOURCE_DIR;
#else
  const std::string dir = fs::path(config.source).has_parent_path() ? fs::path(config.source).parent_path().string() : ".";
#endif
  (void)config;
  const std::string git = "git -C " + shell_quote(dir);
  const std::string commit = first_line(run_capture(git + " rev-parse HEAD 2>/dev/null"));
  Json j = {{"commit", commit.empty() ? "unknown" : commit}};
  if (!commit.empty())
    // dirty: a tracked source file differs from the commit. The outputs
    // (results/, paper/) are left out: rerunning the shipped configs
    // rewrites them, and that does not make the code that ran any different.
    j["dirty"] = !run_capture(git + " status --porcelain --untracked-files=no -- . ':(exclude)results' "
                                    "':(exclude)paper' 2>/dev/null")
                      .empty();
  return j;
}

Json versions() {
  Json j;
  j["riembez"] = RIEMBEZ_VERSION;
  j["eigen"] = std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
               std::to_string(EIGEN_MINOR_VERSION);
#ifdef RIEMBEZ_YAML_CPP_VERSION
  j["yaml-cpp"] = RIEMBEZ_YAML_CPP_VERSION;
#else
  j["yaml-cpp"] = "unknown";  // yaml-cpp 0.7 has no version macro; the build may pass one
#endif
  j["nlohmann_json"] = std::to_string(NLOHMANN_JSON_VERSION_MAJOR) + "." + std::to_string(NLOHMANN_JSON_VERSION_MINOR) +
                       "." + std::to_string(NLOHMANN_JSON_VERSION_PATCH);
#if defined(__clang__)
  j["compiler"] = std::string("clang ") + __clang_version__;
#elif defined(__GNUC__)
  j["compiler"] = std::string("gcc ") + __VERSION__;
#else
  j["compiler"] = "unknown";
#endif
  j["cxx_standard"] = static_cast<long>(__cplusplus);
  return j;
}

Json machine() {
  Json j;
  char host[256] = {0};
  j["hostname"] = ::gethostname(host, sizeof host - 1) == 0 ? std::string(host) : std::string("unknown");
  j["nproc"] = std::thread::hardware_concurrency();
  std::string model = "unknown";
  std::ifstream cpu("/proc/cpuinfo");
  for (std::string line; std::getline(cpu, line);)
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) model = line.substr(line.find_first_not_of(" \t", colon + 1));
      break;
    }
  j["cpu_model"] = model;
  struct utsname u {};
  j["os"] = ::uname(&u) == 0 ? std::string(u.sysname) + " " + u.release + " " + u.machine : std::string("unknown");
  return j;
}

}  // namespace riembez::experiments::detail

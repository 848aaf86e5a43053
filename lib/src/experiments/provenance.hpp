#pragma once
// Where a sweep's results come from, for meta.json: the git commit of the
// source tree, the versions of riembez and its libraries, the machine and
// the time.
#include <string>

#include <nlohmann/json.hpp>

#include "riembez/experiments/config.hpp"

namespace riembez::experiments::detail {

/// Now, in UTC, ISO 8601 ("2026-12-15T14:20:00Z").
std::string utc_now();

/// {"commit": SHA or "unknown", "dirty": bool}. Runs git in child processes:
/// call it before opening a descriptor that children must not inherit (the
/// folder's lock).
nlohmann::json git_info(const SweepConfig& config);

/// riembez, Eigen, yaml-cpp, nlohmann_json, the compiler, the C++ standard.
nlohmann::json versions();

/// Hostname, core count, CPU model, OS.
nlohmann::json machine();

}  // namespace riembez::experiments::detail

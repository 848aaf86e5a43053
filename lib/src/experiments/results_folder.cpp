// The results folder of a sweep (results_folder.hpp).
#include "results_folder.hpp"

#include <fcntl.h>
#include <stdlib.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "riembez/core/error.hpp"

namespace riembez::experiments::detail {

namespace fs = std::filesystem;
using Json = nlohmann::json;

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot read the file");
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

bool exists(const std::string& path) {
  std::error_code ec;
  return fs::exists(path, ec);
}

std::string join_path(const std::string& dir, const std::string& name) {
  return dir.empty() || dir == "." ? name : (dir.back() == '/' ? dir + name : dir + "/" + name);
}

DirLock::DirLock(const std::string& dir) : path_(join_path(dir, ".lock")) {
  fd_ = ::open(path_.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644);
  if (fd_ < 0) throw InputError(dir, "cannot create the lock file " + path_ + " (is the folder writable?)");
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd_);
    throw InputError(dir, "another riembez run is using this folder (" + path_ + " is locked)");
  }
}

DirLock::~DirLock() {
  if (fd_ >= 0) ::close(fd_);
}

std::string cells_dir(const std::string& dir) { return join_path(dir, "cells"); }
std::string cell_file(const std::string& dir, const std::string& id) { return join_path(cells_dir(dir), id + ".csv"); }
std::string trace_file(const std::string& dir, const std::string& id) {
  return join_path(cells_dir(dir), id + ".conv.csv");
}

namespace {
/// Every file a run writes at the top of its folder.
const std::vector<std::string>& owned_files() {
  static const std::vector<std::string> v = {"table.csv", "convergence.csv", "orders.csv",
                                             "meta.json", "cells.csv",       kOwnerFile};
  return v;
}
}  // namespace

/// Whether `dir` holds anything but our lock, the marker and the marker's
/// temporary (a run killed while writing it).
bool has_content(const std::string& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) return false;
  const std::string marker_temp = std::string(".") + kOwnerFile + ".tmp.";
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name != ".lock" && name != kOwnerFile && name.rfind(marker_temp, 0) != 0) return true;
  }
  return false;
}

Json owner_json(const std::string& config_name, const std::string& hash, const std::string& shard) {
  return {{"riembez_owner", kMetaVersion}, {"config_name", config_name}, {"config_hash", hash}, {"shard", shard}};
}

Json read_meta(const std::string& dir) {
  const std::string path = join_path(dir, "meta.json");
  try {
    return Json::parse(read_file(path));
  } catch (const Json::exception& e) {
    throw InputError(path, std::string("not a valid meta.json: ") + e.what());
  }
}

/// Who owns `dir`: the marker, else meta.json (folders written before the
/// marker existed, such as committed results), else nobody.
std::optional<Json> read_owner(const std::string& dir) {
  const std::string marker = join_path(dir, kOwnerFile);
  if (exists(marker)) {
    try {
      return Json::parse(read_file(marker));
    } catch (const Json::exception& e) {
      throw InputError(marker, std::string("not a valid ownership marker: ") + e.what());
    }
  }
  if (!exists(join_path(dir, "meta.json"))) return std::nullopt;
  const Json meta = read_meta(dir);
  return owner_json(meta.value("config_name", ""), meta.value("config_hash", ""),
                    meta.contains("shard") ? meta["shard"].value("text", "1/1") : "1/1");
}

/// Deletes what riembez wrote in `dir` (never anything else).
void remove_owned(const std::string& dir) {
  std::error_code ec;
  for (const std::string& f : owned_files()) fs::remove(join_path(dir, f), ec);
  const std::string cd = cells_dir(dir);
  if (fs::exists(cd, ec)) {
    for (const auto& e : fs::directory_iterator(cd, ec)) {
      const std::string name = e.path().filename().string();
      if (name.size() > 4 && name.compare(name.size() - 4, 4, ".csv") == 0) fs::remove(e.path(), ec);
      else if (name[0] == '.' && name.find(".tmp.") != std::string::npos) fs::remove(e.path(), ec);
    }
    fs::remove(cd, ec);  // only if now empty
  }
}

/// Temporaries of AtomicFile left by a killed run (".NAME.tmp.XXXXXX").
void remove_stale_temporaries(const std::string& dir) {
  std::error_code ec;
  for (const std::string& d : {dir, cells_dir(dir)}) {
    if (!fs::exists(d, ec)) continue;
    for (const auto& e : fs::directory_iterator(d, ec)) {
      const std::string name = e.path().filename().string();
      if (name[0] == '.' && name.find(".tmp.") != std::string::npos) fs::remove(e.path(), ec);
    }
  }
}

std::string shard_text(int K, int M) { return std::to_string(K) + "/" + std::to_string(M); }

/// Refuses, before anything is written into it, a folder that holds
/// something riembez did not write.
void refuse_foreign(const std::string& dir) {
  if (has_content(dir) && !read_owner(dir))
    throw InputError(dir, "the output folder is not empty and holds no riembez results (no meta.json); "
                          "choose another --out");
}

/// Decides whether the run may use `dir` (DESIGN.md "Sweeps": a finished
/// cell is never rerun, results of different configs never mix); called
/// with the lock held. Returns the previous meta.json when resuming and the
/// folder has one (a run killed before writing it has only the marker).
std::optional<Json> check_folder(const std::string& dir, const std::string& hash, const RunOptions& o) {
  const std::optional<Json> owner = read_owner(dir);
  if (!has_content(dir) && !owner) return std::nullopt;
  if (!owner)
    throw InputError(dir, "the output folder is not empty and holds no riembez results (no meta.json); "
                          "choose another --out");
  const std::string old_hash = owner->value("config_hash", "");
  const std::string old_shard = owner->value("shard", "1/1");
  // Only this run's marker (just written, or left by a run of the same
  // config and shard killed before its first file): nothing to resume.
  if (!has_content(dir) && old_hash == hash && old_shard == shard_text(o.shard_index, o.shard_count))
    return std::nullopt;
  if (o.overwrite) {
    remove_owned(dir);
    return std::nullopt;
  }
  if (old_hash != hash)
    throw InputError(dir, "holds results of a different config (hash " + old_hash + " of " +
                              owner->value("config_name", "?") + "; this config's hash is " + hash +
                              "); riembez never mixes results: choose another --out, or --overwrite to delete them");
  if (!o.resume)
    throw InputError(dir, "already holds results of this config (hash " + hash +
                              "); use --resume to finish or reassemble them, or --overwrite to start over");
  if (old_shard != shard_text(o.shard_index, o.shard_count))
    throw InputError(dir, "holds shard " + old_shard + " of this config, not shard " +
                              shard_text(o.shard_index, o.shard_count) + "; resume it with --shard " + old_shard);
  if (!exists(join_path(dir, "meta.json"))) return std::nullopt;
  return read_meta(dir);
}

std::string make_temp_dir(const std::string& name) {
  const char* tmp = std::getenv("TMPDIR");
  std::string tmpl = std::string(tmp && *tmp ? tmp : "/tmp") + "/riembez-smoke-" + name + "-XXXXXX";
  std::vector<char> buf(tmpl.begin(), tmpl.end());
  buf.push_back('\0');
  if (!::mkdtemp(buf.data())) throw Error("cannot create a temporary folder " + tmpl);
  return buf.data();
}

}  // namespace riembez::experiments::detail

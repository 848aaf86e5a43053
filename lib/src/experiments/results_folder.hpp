#pragma once
// A sweep's results folder: who owns it (the ownership marker, or meta.json
// for folders written before the marker), the lock that keeps two runs out
// of one folder, the decision to start, resume or refuse, and the paths of
// the cell files. The guarantees are documented in sweep.hpp.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "riembez/experiments/sweep.hpp"

namespace riembez::experiments::detail {

/// The version of the layout written to meta.json and the marker.
constexpr int kMetaVersion = 1;

/// The folder's ownership marker: the config hash and shard a run writes
/// before anything else (before the lock, the cells and meta.json, which
/// needs git and can take tens of milliseconds), atomically, so that a run
/// killed at any moment leaves a folder that is either untouched or
/// recognisably this config's, and --resume finishes it.
constexpr const char* kOwnerFile = ".riembez-owner";

std::string read_file(const std::string& path);
bool exists(const std::string& path);
std::string join_path(const std::string& dir, const std::string& name);

/// An exclusive flock on DIR/.lock for the run: two runs writing one folder
/// would corrupt each other's view of which cells are done. The kernel drops
/// the lock when the process dies (kill -9 included), so it never goes stale.
class DirLock {
 public:
  explicit DirLock(const std::string& dir);
  ~DirLock();
  DirLock(const DirLock&) = delete;
  DirLock& operator=(const DirLock&) = delete;

 private:
  std::string path_;
  int fd_ = -1;
};

/// Whether `dir` holds anything but our lock, the marker and the marker's
/// temporary (a run killed while writing it).
bool has_content(const std::string& dir);
nlohmann::json owner_json(const std::string& config_name, const std::string& hash, const std::string& shard);
nlohmann::json read_meta(const std::string& dir);
/// Who owns `dir`: the marker, else meta.json, else nobody.
std::optional<nlohmann::json> read_owner(const std::string& dir);
/// Deletes what riembez wrote in `dir` (never anything else).
void remove_owned(const std::string& dir);
/// Temporaries of AtomicFile left by a killed run (".NAME.tmp.XXXXXX").
void remove_stale_temporaries(const std::string& dir);
std::string shard_text(int K, int M);
/// Refuses, before anything is written into it, a folder that holds
/// something riembez did not write.
void refuse_foreign(const std::string& dir);
/// Whether the run may use `dir`, decided with the lock held; the previous
/// meta.json when resuming a folder that has one.
std::optional<nlohmann::json> check_folder(const std::string& dir, const std::string& hash, const RunOptions& o);

std::string cells_dir(const std::string& dir);
std::string cell_file(const std::string& dir, const std::string& id);
std::string trace_file(const std::string& dir, const std::string& id);

/// A new folder $TMPDIR/riembez-smoke-NAME-XXXXXX (for --smoke without --out).
std::string make_temp_dir(const std::string& name);

}  // namespace riembez::experiments::detail

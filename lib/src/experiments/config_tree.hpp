#pragma once
// The YAML tree of a sweep config: YAML turned into a small tree of our own
// (CNode) that keeps, for every key and value, the file and line it was
// written at, with the `base:` chain merged on it (Hydra style: maps merge
// key by key, any other value -- lists included -- replaces the base's, and
// `null` deletes the base's key), so that an error in an inherited value
// still names the file and line where it was written. The schema reads it
// (config.cpp).
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "riembez/experiments/io.hpp"

namespace riembez::experiments::detail {

struct Loc {
  std::string file;
  int line = 0;  // 1-based; 0 unknown
  std::string str() const { return line > 0 ? file + ":" + std::to_string(line) : file; }
};

struct CNode {
  enum class Kind { Null, Scalar, Sequence, Map } kind = Kind::Null;
  std::string scalar;
  bool quoted = false;  // a quoted scalar is text, never a number or bool
  std::vector<CNode> items;                         // Sequence
  std::vector<std::pair<std::string, CNode>> map;   // Map, in document order
  std::vector<Loc> key_locs;                        // Map: where each key was written
  Loc loc;

  const CNode* find(const std::string& key) const {
    for (const auto& [k, v] : map)
      if (k == key) return &v;
    return nullptr;
  }
  Loc key_loc(const std::string& key) const {
    for (std::size_t i = 0; i < map.size(); ++i)
      if (map[i].first == key) return key_locs[i];
    return loc;
  }
};

/// The text of a file a config reads (`what` names it in messages: "the
/// config", "the base config", "the data file"): a regular file, or with
/// `pipes` also a pipe, of at most `max_bytes` bytes, read in one pass that
/// stops at the cap. InputError at `where` otherwise (a device, a
/// directory, a file over the cap, a read error).
std::string read_text(const std::string& path, const std::string& where, const std::string& what, bool pipes = false,
                      std::uint64_t max_bytes = io::kDefaultMaxInputBytes);
/// `path` relative to the folder of `relative_to_file`, lexically normalised.
std::string resolve_path(const std::string& relative_to_file, const std::string& path);
/// The file name without folder and extension ("configs/x.yaml" -> "x").
std::string stem_of(const std::string& path);

/// The tree of `source` with its `base:` chain merged in (`files` receives
/// the config file, then its bases). `name` and `base` are never inherited:
/// a derived config is a different sweep with its own name (and output
/// folder). InputError for text that is not UTF-8, bad YAML, a cycle of
/// bases, a chain deeper than 16, a YAML alias of a node that contains it,
/// aliases that add more than 10^5 values (keys included) when expanded,
/// nesting deeper than 64.
CNode load_tree(const std::string& text, const std::string& source, std::vector<std::string>& files, int depth = 0);

}  // namespace riembez::experiments::detail

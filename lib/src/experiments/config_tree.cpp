// The YAML tree of a sweep config (config_tree.hpp).
#include "config_tree.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <vector>

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include "riembez/core/error.hpp"

namespace riembez::experiments::detail {
namespace {

Loc mark_loc(const YAML::Mark& m, const std::string& file) {
  return Loc{file, m.line >= 0 ? m.line + 1 : 0};
}

/// Limits of one config's tree. yaml-cpp keeps an alias as a reference to
/// its anchor, so a file of a few lines can name 10^9 nodes (nested aliases
/// of aliases), and a node can contain itself. ExpansionCheck measures the
/// expanded tree from the parser's events, in time linear in the text,
/// before any of it is built. What is written costs time and memory in
/// proportion to the text (which the reader caps); the limit is on what the
/// aliases add. The largest shipped config has under 100 nodes in all; 10^5
/// added nodes build in about 0.05 s and 30 MB (10^6 took 0.4 s and 200 MB
/// in Release, several seconds instrumented).
constexpr std::uint64_t kMaxAliasNodes = 100000;
constexpr int kMaxConfigDepth = 64;

/// The offset of the first byte of `s` that does not belong to a well-formed
/// UTF-8 sequence, or npos. Strict, as the resolved JSON's writer
/// (nlohmann::json) is: no overlong forms, no UTF-16 surrogates
/// (U+D800-DFFF), nothing above U+10FFFF.
std::size_t first_invalid_utf8(const std::string& s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      ++i;
      continue;
    }
    // The sequence length, and the range of its second byte (which rules out
    // the overlong forms, the surrogates and code points above U+10FFFF).
    std::size_t len = 0;
    unsigned char lo = 0x80, hi = 0xBF;
    if (c >= 0xC2 && c <= 0xDF) len = 2;
    else if (c == 0xE0) len = 3, lo = 0xA0;
    else if (c >= 0xE1 && c <= 0xEC) len = 3;
    else if (c == 0xED) len = 3, hi = 0x9F;
    else if (c >= 0xEE && c <= 0xEF) len = 3;
    else if (c == 0xF0) len = 4, lo = 0x90;
    else if (c >= 0xF1 && c <= 0xF3) len = 4;
    else if (c == 0xF4) len = 4, hi = 0x8F;
    else return i;
    if (i + len > s.size()) return i;
    for (std::size_t k = 1; k < len; ++k) {
      const unsigned char b = static_cast<unsigned char>(s[i + k]);
      if (k == 1 ? (b < lo || b > hi) : (b < 0x80 || b > 0xBF)) return i;
    }
    i += len;
  }
  return std::string::npos;
}

std::string hex_byte(char c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "0x%02X", static_cast<unsigned>(static_cast<unsigned char>(c)));
  return buf;
}

/// Refuses text that is not UTF-8, naming the line and the byte in it. A
/// config's strings end up in the resolved JSON (meta.json, the hash), and a
/// JSON writer cannot write bytes that are not UTF-8: such text must be an
/// input error here, not an internal failure when the run starts.
void require_utf8(const std::string& text, const std::string& file) {
  const std::size_t at = first_invalid_utf8(text);
  if (at == std::string::npos) return;
  const std::size_t line_start = text.rfind('\n', at == 0 ? 0 : at - 1);
  const std::size_t column = at - (line_start == std::string::npos || at == 0 ? 0 : line_start + 1) + 1;
  const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
  throw InputError(Loc{file, line}.str(), "not valid UTF-8: byte " + std::to_string(column) + " of the line (" +
                                               hex_byte(text[at]) + ", byte " + std::to_string(at + 1) +
                                               " of the file); a config must be UTF-8 text (saved as Latin-1?)");
}

/// The depth of the first document of a YAML text, and the nodes (keys
/// included) its aliases add, with every alias expanded, from the parser's
/// events, which name an alias by the anchor it refers to: each anchored
/// node's expanded size and height are recorded when it ends, and an alias
/// adds them. InputError at the line of the event that passes a limit, and
/// for an alias of a node that has not ended yet: the node contains itself.
class ExpansionCheck : public YAML::EventHandler {
 public:
  explicit ExpansionCheck(const std::string& file) : file_(file) {}

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& m, YAML::anchor_t anchor) override { leaf(m, anchor); }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t anchor, const std::string&) override {
    leaf(m, anchor);
  }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t anchor) override {
    const auto it = ended_.find(anchor);
    if (it == ended_.end())
      throw InputError(mark_loc(m, file_).str(), "a YAML alias of a node that contains it (the node would be infinite)");
    check_depth(m, it->second.height);
    // Stops a bomb at the alias that passes the limit. No overflow: an
    // alias adds at most what is written plus what the limit let through.
    alias_nodes_ += it->second.nodes;
    if (alias_nodes_ > kMaxAliasNodes)
      throw InputError(mark_loc(m, file_).str(), "the config's YAML aliases expand to more than " +
                                                     std::to_string(kMaxAliasNodes) + " values (nested aliases?)");
    attach(it->second);
  }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    open(m, anchor);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t anchor, YAML::EmitterStyle::value) override {
    open(m, anchor);
  }
  void OnMapEnd() override { close(); }

 private:
  struct Size {
    std::uint64_t nodes = 0;
    int height = 0;  ///< 0 for a scalar
  };
  struct Open {
    YAML::anchor_t anchor;
    Size size;
  };

  /// A node of height `height` met under the innermost open collection (or
  /// as the document) must not reach below the depth limit.
  void check_depth(const YAML::Mark& m, int height) const {
    if (static_cast<int>(open_.size()) + height > kMaxConfigDepth)
      throw InputError(mark_loc(m, file_).str(), "the config nests deeper than " + std::to_string(kMaxConfigDepth) +
                                                     " levels once its YAML aliases are expanded");
  }
  /// A finished child joins its parent's size.
  void attach(const Size& child) {
    if (open_.empty()) return;
    Size& parent = open_.back().size;
    parent.nodes += child.nodes;
    parent.height = std::max(parent.height, child.height + 1);
  }
  void leaf(const YAML::Mark& m, YAML::anchor_t anchor) {
    check_depth(m, 0);
    if (anchor != YAML::NullAnchor) ended_[anchor] = Size{1, 0};
    attach(Size{1, 0});
  }
  void open(const YAML::Mark& m, YAML::anchor_t anchor) {
    check_depth(m, 0);
    open_.push_back(Open{anchor, Size{1, 0}});
  }
  void close() {
    const Open done = open_.back();
    open_.pop_back();
    if (done.anchor != YAML::NullAnchor) ended_[done.anchor] = done.size;
    attach(done.size);
  }

  std::string file_;
  std::vector<Open> open_;
  std::map<YAML::anchor_t, Size> ended_;
  std::uint64_t alias_nodes_ = 0;
};

/// The text is UTF-8 (require_utf8), but a value is what yaml-cpp made of it
/// after decoding its escapes, and that need not be: the fuzzer found a
/// config whose resolved JSON could not be written (nlohmann::json's
/// type_error 316, an exception that is not an InputError).
void require_utf8_value(const std::string& value, const Loc& at) {
  const std::size_t bad = first_invalid_utf8(value);
  if (bad == std::string::npos) return;
  throw InputError(at.str(), "a value that is not valid UTF-8 once YAML's escapes are decoded (byte " +
                                 std::to_string(bad + 1) + " of it); write the characters themselves");
}

CNode build(const YAML::Node& y, const std::string& file, const Loc& fallback) {
  CNode n;
  n.loc = mark_loc(y.Mark(), file);
  if (n.loc.line == 0) n.loc = fallback;
  switch (y.Type()) {
    case YAML::NodeType::Undefined:
    case YAML::NodeType::Null:
      n.kind = CNode::Kind::Null;
      break;
    case YAML::NodeType::Scalar:
      n.kind = CNode::Kind::Scalar;
      n.scalar = y.Scalar();
      n.quoted = y.Tag() == "!";  // yaml-cpp tags non-plain (quoted) scalars "!"
      require_utf8_value(n.scalar, n.loc);
      break;
    case YAML::NodeType::Sequence:
      n.kind = CNode::Kind::Sequence;
      for (const auto& item : y) n.items.push_back(build(item, file, n.loc));
      break;
    case YAML::NodeType::Map: {
      n.kind = CNode::Kind::Map;
      std::set<std::string> keys;  // a map of k keys: k log k, not k^2
      for (const auto& kv : y) {
        const Loc kloc = mark_loc(kv.first.Mark(), file);
        if (!kv.first.IsScalar()) throw InputError(kloc.str(), "a key must be a plain name");
        const std::string key = kv.first.Scalar();
        require_utf8_value(key, kloc);
        if (!keys.insert(key).second) throw InputError(kloc.str(), "duplicate key '" + key + "'");
        n.map.emplace_back(key, build(kv.second, file, kloc));
        n.key_locs.push_back(kloc);
      }
      break;
    }
  }
  return n;
}

/// Hydra-style merge: `over` overrides `base`.
CNode merge(const CNode& base, const CNode& over) {
  if (base.kind != CNode::Kind::Map || over.kind != CNode::Kind::Map) return over;
  CNode out = base;
  out.loc = over.loc;
  for (std::size_t i = 0; i < over.map.size(); ++i) {
    const std::string& key = over.map[i].first;
    const CNode& value = over.map[i].second;
    // Named references, not a structured binding: C++17 does not let a lambda
    // capture a structured binding (clang rejects it; GCC takes it as an extension).
    auto it = std::find_if(out.map.begin(), out.map.end(), [&](const auto& kv) { return kv.first == key; });
    if (value.kind == CNode::Kind::Null) {  // `key: null` (or `key: ~`) deletes the base's key
      if (it != out.map.end()) {
        out.key_locs.erase(out.key_locs.begin() + (it - out.map.begin()));
        out.map.erase(it);
      }
      continue;
    }
    if (it == out.map.end()) {
      out.map.emplace_back(key, value);
      out.key_locs.push_back(over.key_locs[i]);
    } else {
      it->second = merge(it->second, value);
      out.key_locs[static_cast<std::size_t>(it - out.map.begin())] = over.key_locs[i];
    }
  }
  return out;
}

std::string dir_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
}

CNode parse_yaml(const std::string& text, const std::string& source) {
  require_utf8(text, source);
  YAML::Node root;
  try {
    // The same parser and document as YAML::Load, measured first: the
    // recursive build below then walks a tree known to be finite and small.
    std::istringstream in(text);
    YAML::Parser parser(in);
    ExpansionCheck check(source);
    parser.HandleNextDocument(check);
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(mark_loc(e.mark, source).str(), "not valid YAML: " + e.msg);
  }
  CNode n = build(root, source, Loc{source, 1});
  if (n.kind == CNode::Kind::Null) throw InputError(source, "the config is empty");
  if (n.kind != CNode::Kind::Map) throw InputError(n.loc.str(), "a config must be a map of keys (name:, methods:, ...)");
  return n;
}

}  // namespace

std::string read_text(const std::string& path, const std::string& where, const std::string& what, bool pipes,
                      std::uint64_t max_bytes) {
  const std::string name = what + " '" + path + "'";
  // O_NONBLOCK: opening a FIFO that nobody writes to would otherwise wait
  // for a writer before fstat could refuse it. It changes nothing for a
  // regular file; a pipe that is accepted is made blocking again below.
  int fd = -1;
  do fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  while (fd < 0 && errno == EINTR);
  if (fd < 0) throw InputError(where, "cannot read " + name + ": " + std::strerror(errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw InputError(where, "cannot read " + name + ": " + std::strerror(errno));
  // Regular files only (a device such as /dev/zero never ends, a directory
  // has no text); the config named on the command line may also be a pipe,
  // so that process substitution, <(...), works.
  const bool pipe = S_ISFIFO(st.st_mode);
  if (!S_ISREG(st.st_mode) && !(pipes && pipe)) {
    const std::string kind = S_ISDIR(st.st_mode)   ? "a directory"
                             : S_ISCHR(st.st_mode) ? "a character device"
                             : S_ISBLK(st.st_mode) ? "a block device"
                             : pipe                ? "a pipe"
                             : S_ISSOCK(st.st_mode) ? "a socket"
                                                   : "not a regular file";
    throw InputError(where, "cannot read " + name + ": it is " + kind + ", not a regular file");
  }
  if (pipe) ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
  if (S_ISREG(st.st_mode) && static_cast<std::uint64_t>(st.st_size) > max_bytes)
    throw InputError(where, name + " has " + std::to_string(st.st_size) + " bytes, more than the input cap of " +
                                std::to_string(max_bytes));
  std::string text;
  std::vector<char> buf(std::size_t{1} << 16);
  while (true) {
    // Never more than max_bytes + 1 bytes: one past the cap proves the
    // input is over it (a pipe, or a file that grew after fstat).
    const std::size_t want = static_cast<std::size_t>(std::min<std::uint64_t>(buf.size(), max_bytes + 1 - text.size()));
    const ssize_t got = ::read(fd, buf.data(), want);
    if (got < 0) {
      if (errno == EINTR) continue;
      throw InputError(where, "cannot read " + name + ": " + std::strerror(errno));
    }
    if (got == 0) break;
    text.append(buf.data(), static_cast<std::size_t>(got));
    if (text.size() > max_bytes)
      throw InputError(where, name + " has more than " + std::to_string(max_bytes) +
                                  " bytes, the input cap; stopped reading there");
  }
  return text;
}

/// `path` relative to the folder of `relative_to_file`, lexically normalised
/// (so that a base: cycle through "./x.yaml" and "x.yaml" is recognised).
std::string resolve_path(const std::string& relative_to_file, const std::string& path) {
  if (path.empty()) return path;
  const std::string d = dir_of(relative_to_file);
  const std::filesystem::path p = path[0] == '/' || d == "." ? std::filesystem::path(path)
                                                              : std::filesystem::path(d) / path;
  return p.lexically_normal().string();
}

std::string stem_of(const std::string& path) {
  std::string base = path.substr(path.find_last_of('/') == std::string::npos ? 0 : path.find_last_of('/') + 1);
  const auto dot = base.find_last_of('.');
  return dot == std::string::npos || dot == 0 ? base : base.substr(0, dot);
}

/// The tree of `source` with its `base:` chain merged in. `name` and `base`
/// are never inherited: a derived config is a different sweep with its own
/// name (and output folder).
CNode load_tree(const std::string& text, const std::string& source, std::vector<std::string>& files, int depth) {
  if (depth > 16) throw InputError(source, "base: chain deeper than 16 configs");
  CNode tree = parse_yaml(text, source);
  if (std::find(files.begin(), files.end(), std::filesystem::path(source).lexically_normal().string()) != files.end() ||
      std::find(files.begin(), files.end(), source) != files.end())
    throw InputError(source, "base: cycle (the config includes itself)");
  files.push_back(std::filesystem::path(source).lexically_normal().string());
  const CNode* base = tree.find("base");
  if (!base) return tree;
  if (base->kind != CNode::Kind::Scalar || base->scalar.empty())
    throw InputError(base->loc.str(), "base: expected the path of another config file");
  const std::string base_path = resolve_path(source, base->scalar);
  if (std::find(files.begin(), files.end(), base_path) != files.end())
    throw InputError(base->loc.str(), "base: cycle ('" + base->scalar + "' includes this config again)");
  CNode parent = load_tree(read_text(base_path, base->loc.str(), "the base config"), base_path, files, depth + 1);
  for (const char* own : {"base", "name"}) {
    auto it = std::find_if(parent.map.begin(), parent.map.end(), [&](const auto& kv) { return kv.first == own; });
    if (it != parent.map.end()) {
      parent.key_locs.erase(parent.key_locs.begin() + (it - parent.map.begin()));
      parent.map.erase(it);
    }
  }
  CNode merged = merge(parent, tree);
  auto it = std::find_if(merged.map.begin(), merged.map.end(), [](const auto& kv) { return kv.first == "base"; });
  merged.key_locs.erase(merged.key_locs.begin() + (it - merged.map.begin()));
  merged.map.erase(it);
  return merged;
}

}  // namespace riembez::experiments::detail

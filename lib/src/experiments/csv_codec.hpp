#pragma once
// The CSV codec of the sweep's tables (RFC 4180; the public field, line and
// parse functions are declared in sweep.hpp): whole tables to text, and a
// table read back with its header checked.
#include <string>
#include <vector>

#include "riembez/experiments/sweep.hpp"

namespace riembez::experiments::detail {

using Rows = std::vector<std::vector<std::string>>;

/// The header line, then one line per row.
std::string csv_text(const std::vector<std::string>& header, const Rows& rows);
/// The records of the file at `path` after its header, which must be
/// `header`; every record must have as many fields. Throws InputError.
Rows read_table(const std::string& path, const std::vector<std::string>& header);
/// The index of `name` in `header` (header.size() if absent).
std::size_t column(const std::vector<std::string>& header, const std::string& name);

}  // namespace riembez::experiments::detail

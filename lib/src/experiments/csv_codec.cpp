// The CSV codec (csv_codec.hpp and the CSV functions of sweep.hpp).
#include "csv_codec.hpp"

#include <algorithm>

#include "results_folder.hpp"
#include "riembez/core/error.hpp"

namespace riembez::experiments {

std::string csv_field(const std::string& v) {
  const bool quote = v.find_first_of(",\"\r\n") != std::string::npos ||
                     (!v.empty() && (v.front() == ' ' || v.back() == ' ' || v.front() == '\t' || v.back() == '\t'));
  if (!quote) return v;
  std::string out = "\"";
  for (char c : v) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string csv_line(const std::vector<std::string>& fields) {
  std::string s;
  for (std::size_t i = 0; i < fields.size(); ++i) s += (i ? "," : "") + csv_field(fields[i]);
  return s + "\n";
}

std::vector<std::vector<std::string>> parse_csv(const std::string& text, const std::string& source) {
  detail::Rows rows;
  std::vector<std::string> record;
  std::string field;
  int line = 1;
  std::size_t i = 0;
  const std::size_t n = text.size();
  bool record_open = false;  // something of the current record has been read
  while (i < n) {
    const char c = text[i];
    if (c == '"' && field.empty()) {
      // A quoted field: runs to the matching quote; "" is a quote.
      const int start_line = line;
      ++i;
      bool closed = false;
      while (i < n) {
        if (text[i] == '"') {
          if (i + 1 < n && text[i + 1] == '"') {
            field += '"';
            i += 2;
            continue;
          }
          ++i;
          closed = true;
          break;
        }
        if (text[i] == '\n') ++line;
        field += text[i++];
      }
      if (!closed) throw InputError(source + ":" + std::to_string(start_line), "unterminated quoted field");
      if (i < n && text[i] != ',' && text[i] != '\n' && text[i] != '\r')
        throw InputError(source + ":" + std::to_string(line), "unexpected character after a closing quote");
      record_open = true;
      continue;
    }
    if (c == ',') {
      record.push_back(std::move(field));
      field.clear();
      record_open = true;
      ++i;
    } else if (c == '\n' || c == '\r') {
      if (c == '\r' && i + 1 < n && text[i + 1] == '\n') ++i;
      ++i;
      if (record_open || !field.empty()) {
        record.push_back(std::move(field));
        rows.push_back(std::move(record));
      }
      field.clear();
      record.clear();
      record_open = false;
      ++line;
    } else {
      field += c;
      record_open = true;
      ++i;
    }
  }
  if (record_open || !field.empty()) {
    record.push_back(std::move(field));
    rows.push_back(std::move(record));
  }
  return rows;
}

namespace detail {

std::string csv_text(const std::vector<std::string>& header, const Rows& rows) {
  std::string s = csv_line(header);
  for (const auto& r : rows) s += csv_line(r);
  return s;
}

Rows read_table(const std::string& path, const std::vector<std::string>& header) {
  Rows rows = parse_csv(read_file(path), path);
  if (rows.empty() || rows.front() != header)
    throw InputError(path, "not a table of this riembez version (unexpected header); rerun without it");
  rows.erase(rows.begin());
  for (std::size_t i = 0; i < rows.size(); ++i)
    if (rows[i].size() != header.size())
      throw InputError(path, "record " + std::to_string(i + 2) + " has " + std::to_string(rows[i].size()) +
                                 " fields, expected " + std::to_string(header.size()));
  return rows;
}

std::size_t column(const std::vector<std::string>& header, const std::string& name) {
  return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
}

}  // namespace detail
}  // namespace riembez::experiments

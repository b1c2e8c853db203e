// Tidy CSV tables as text (see table.h).
#include "check/table.h"

#include <cstdlib>

#include "io/errors.h"

namespace talus::check {

int TextTable::column(const std::string& name) const {
  for (size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return static_cast<int>(i);
  return -1;
}

TextTable parse_text_csv(std::string_view text, const std::string& file) {
  std::vector<std::vector<std::string>> lines;
  std::vector<std::string> row;
  std::string cell;
  bool quoted = false, any = false;
  int line = 1, start_line = 1;
  auto end_row = [&] {
    row.push_back(cell);
    cell.clear();
    if (!(row.size() == 1 && row[0].empty() && !any)) lines.push_back(row);
    row.clear();
    any = false;
  };
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        cell += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        if (c == '\n') ++line;
        cell += c;
      }
      continue;
    }
    if (c == '"') {
      quoted = true;
      any = true;
      start_line = line;
    } else if (c == ',') {
      row.push_back(cell);
      cell.clear();
      any = true;
    } else if (c == '\n') {
      end_row();
      ++line;
    } else if (c != '\r') {
      cell += c;
      any = true;
    }
  }
  if (quoted) throw ConfigError(file + ":" + std::to_string(start_line) + ": a quoted cell is not closed");
  if (!cell.empty() || !row.empty() || any) end_row();
  if (lines.empty()) throw ConfigError(file + ":1: empty table (expected a header line)");
  TextTable t;
  t.columns = lines.front();
  for (size_t i = 1; i < lines.size(); ++i) {
    if (lines[i].size() != t.columns.size())
      throw ConfigError(file + ":" + std::to_string(i + 1) + ": expected " + std::to_string(t.columns.size()) +
                        " cells, got " + std::to_string(lines[i].size()));
    t.rows.push_back(std::move(lines[i]));
  }
  return t;
}

bool parse_number(const std::string& cell, double& value) {
  if (cell.empty()) return false;
  char* end = nullptr;
  value = std::strtod(cell.c_str(), &end);
  return end == cell.c_str() + cell.size();
}

std::vector<std::string> table_key(const TextTable& t) {
  std::vector<std::string> key;
  for (const char* k : {"study", "case", "id"})
    if (t.column(k) >= 0) key.push_back(k);
  return key;
}

std::string row_key(const TextTable& t, size_t row, const std::vector<std::string>& key) {
  if (key.empty()) return "#" + std::to_string(row + 1);
  std::string k;
  for (const auto& c : key) k += (k.empty() ? "" : "/") + t.rows[row][static_cast<size_t>(t.column(c))];
  return k;
}

}  // namespace talus::check

// Tidy CSV tables as text (sweep.csv, figure data): a header line, then rows of cells that are
// numbers or text; RFC 4180 quoting ("a,b", "say ""x""").
#pragma once
#include <string>
#include <string_view>
#include <vector>

namespace talus::check {

struct TextTable {
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;  // every row has columns.size() cells
  int column(const std::string& name) const;  // index or -1
};
// ConfigError "file:line: ..." when a row has the wrong number of cells or a quote is not closed
TextTable parse_text_csv(std::string_view text, const std::string& file);
// the whole cell is a number (strtod); "nan", "inf" included
bool parse_number(const std::string& cell, double& value);
// the key columns of a table: those of "study", "case", "id" it has, in that order; none: rows by number
std::vector<std::string> table_key(const TextTable& t);
// "free-motion/classical" (key cells joined by '/'), or "#<row number>" without key columns
std::string row_key(const TextTable& t, size_t row, const std::vector<std::string>& key);

}  // namespace talus::check

// File access of the regression checker: one place that reads and writes, forwarding to io/.
#pragma once
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/io.h"

namespace talus::check {

// whole file; MissingInputError naming the path
std::string read_text(const std::filesystem::path& path);
// tmp + fsync + rename (io::write_file); IoError naming the path
void write_text(const std::filesystem::path& path, std::string_view data);

// a parsed JSON file that can name the place of a value
struct Json {
  nlohmann::json root;
  std::string file;
  std::vector<io::JsonDoc> doc;  // the positions, when parsed from a file (0 or 1 element)
  // "file:line:col: /pointer" (or "file: /pointer" without positions)
  std::string where(const nlohmann::json::json_pointer& ptr) const;
};
// MissingInputError if unreadable, ConfigError "file:line:col: ..." if malformed
Json load_json(const std::filesystem::path& path);

// numeric CSV with a header line; ConfigError naming file:line when malformed
using Csv = io::Table;
Csv load_csv(const std::filesystem::path& path);

}  // namespace talus::check

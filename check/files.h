// File access of the regression checker: one place that reads and writes, forwarding to io/.
#pragma once
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/io.h"
#include "io/run_folder.h"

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

// the run folder as io/run_folder.h reads it: manifest.json's cases and each case's files
using io::run_folder::CaseEntry;
using io::run_folder::FileSets;
using io::run_folder::RunFolder;
using io::run_folder::files_below;
using io::run_folder::read_run_folder;
using io::run_folder::split_files;

}  // namespace talus::check

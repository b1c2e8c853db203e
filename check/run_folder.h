// What the checker reads of a run folder: manifest.json's cases and each case's comparable files.
#pragma once
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "check/files.h"

namespace talus::check {

struct CaseEntry {
  std::string id;      // "study/case"
  std::string dir;     // relative to the run folder
  std::string status;  // "ok" | "failed" | ...
  nlohmann::json entry;      // the manifest's object
  nlohmann::json::json_pointer ptr;  // where it sits in manifest.json
  bool has_solver = false;
  double solver_rtol = 1e-10, solver_atol = 1e-10;
};

struct RunFolder {
  std::filesystem::path root;
  Json manifest;
  std::vector<CaseEntry> cases;  // manifest order
  const CaseEntry* find(const std::string& id) const;
};

// reads RUN/manifest.json and checks the shape the checker needs; MissingInputError / ConfigError
RunFolder read_run_folder(const std::filesystem::path& root);

// every regular file and symbolic link below `dir` (links not followed), relative to it, sorted; leaves out
// RUN/.check/ (the checker's own reports) and hidden top-level entries (staging folders)
std::vector<std::string> files_below(const std::filesystem::path& dir);

// a run folder's files, split by owner: per case (relative to its case folder) and the run's own
// (relative to the run folder, everything not below a case folder)
struct FileSets {
  std::map<std::string, std::vector<std::string>> by_case;  // case id -> files
  std::vector<std::string> run;
};
FileSets split_files(const RunFolder& rf);

}  // namespace talus::check

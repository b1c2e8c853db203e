// What the checker reads of a run folder: manifest.json's cases and each case's comparable files.
#pragma once
#include <filesystem>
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

// the files `talus check` compares and `--update` copies for one case, relative to the case folder,
// sorted: timeseries.csv, model.json, video.webm, video.mp4 (when present) and every *.png below it
std::vector<std::string> comparable_files(const std::filesystem::path& case_dir);

}  // namespace talus::check

// Running an experiment into a (staging) run folder: every case, the cost runs, the manifest,
// cost.csv and findings.json. Rendering and the report are added by the caller (app/).
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "runner/experiment.h"

namespace talus::runner {

struct RunOptions {
  std::vector<std::string> studies, cases;  // filters (empty = all); a case filter is "id" or "study/id"
  int jobs = 1;
  int shard_index = 0, shard_count = 1;     // run the cases with (index mod count) == shard_index
  bool cost = true;
  bool progress = true;                     // live progress on stderr (a line on a terminal)
};

struct RunSummary {
  int cases = 0, failed = 0;
  double numerics_wall_s = 0.0;
};

// writes into `dir` (an existing, empty folder): experiment.json, <study>/<case>/*, cost.csv,
// findings.json and manifest.json (without its file list)
RunSummary run_experiment(const Experiment& ex, const std::filesystem::path& dir, const RunOptions& opt);

// the cases selected by the options, in experiment order
std::vector<const CaseSpec*> select_cases(const Experiment& ex, const RunOptions& opt);

}  // namespace talus::runner

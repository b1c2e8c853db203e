// The run folder's contract in code (docs/LAYOUT.md): the names of its files and typed readers and
// writers for the ones more than one module reads (cost.csv, each case's timeseries.csv, the
// manifest's case list). runner writes a run folder with these; reports, check and the claims
// read it with these. Messages name the file (and line) as everywhere in talus.
#pragma once
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/io.h"

namespace talus::io::run_folder {

inline constexpr const char* kManifest = "manifest.json";
inline constexpr const char* kExperiment = "experiment.json";
inline constexpr const char* kCost = "cost.csv";
inline constexpr const char* kFindings = "findings.json";
inline constexpr const char* kRunLog = "run.log";
inline constexpr const char* kIndex = "index.html";
inline constexpr const char* kFigures = "figures";
inline constexpr const char* kTimeseries = "timeseries.csv";
inline constexpr const char* kModel = "model.json";

// "<study>/<case>", the case's folder relative to the run folder
std::string case_dir(const std::string& study, const std::string& id);

// one row of cost.csv: study,case,horizon_s,nfe,nfe_ls,nsteps,nje,netf,nni,nncf,wall_s,status
struct CostRow {
  std::string study, id, status;
  double horizon_s = 0.0;
  std::map<std::string, double> counters;  // every numeric column but horizon_s (wall_s included)
};
// the rows of cost.csv's text; ConfigError naming file:line when malformed
std::vector<CostRow> parse_cost_csv(const std::string& text, const std::string& file_name);
std::vector<CostRow> read_cost_csv(const std::filesystem::path& file);
// cost.csv from the manifest's "cost" entries (study, case, horizon_s, counters, wall_s, status)
std::string cost_csv(const nlohmann::json& cost);

// a case's timeseries.csv (io::read_csv)
Table read_timeseries(const std::filesystem::path& run_dir, const std::string& case_dir);

}  // namespace talus::io::run_folder

#include "runner/merge.h"

#include <algorithm>
#include <map>

#include "io/io.h"
#include "io/run_folder.h"
#include "runner/claims.h"

namespace talus::runner {

namespace fs = std::filesystem;

RunSummary merge_runs(const std::vector<fs::path>& shards, const fs::path& dir) {
  if (shards.empty()) throw UsageError("merge needs at least one run folder");
  RunSummary sum;
  json first;
  std::map<size_t, json> cases;                 // by index in the experiment
  std::vector<json> cost;
  std::string log;
  for (const auto& shard : shards) {
    const fs::path mpath = shard / "manifest.json";
    const io::JsonDoc doc = io::JsonDoc::load(mpath);
    const json& m = doc.root();
    if (!m.contains("experiment") || !m.contains("cases") || !m["cases"].is_array())
      throw ConfigError(mpath.string() + ": expected a talus run manifest with \"experiment\" and \"cases\"");
    if (first.is_null()) {
      first = m;
      io::write_file(dir / "experiment.json", io::read_file(shard / "experiment.json"));
    } else if (m["experiment"]["sha256"] != first["experiment"]["sha256"]) {
      throw ConfigError(mpath.string() + ": expected a shard of the same experiment (sha256 " +
                        first["experiment"]["sha256"].get<std::string>() + "), got " + m["experiment"]["sha256"].dump());
    }
    for (const auto& c : m["cases"]) {
      const size_t index = c.value("index", size_t{0});
      if (cases.count(index))
        throw ConfigError(mpath.string() + ": case " + c["dir"].get<std::string>() + " is also in another shard");
      const fs::path from = shard / c["dir"].get<std::string>(), to = dir / c["dir"].get<std::string>();
      fs::create_directories(to);
      for (const auto& e : fs::recursive_directory_iterator(from)) {
        const fs::path rel = fs::relative(e.path(), from);
        if (e.is_directory()) fs::create_directories(to / rel);
        else if (e.is_regular_file()) io::write_file(to / rel, io::read_file(e.path()));
      }
      cases[index] = c;
    }
    if (m.contains("cost"))
      for (const auto& e : m["cost"]) cost.push_back(e);
    if (m.contains("numerics_wall_s")) sum.numerics_wall_s += m["numerics_wall_s"].get<double>();
    if (fs::exists(shard / "run.log")) log += io::read_file(shard / "run.log");
  }
  std::stable_sort(cost.begin(), cost.end(), [](const json& a, const json& b) {
    return std::pair(a.value("index", size_t{0}), a["horizon_s"].get<double>()) <
           std::pair(b.value("index", size_t{0}), b["horizon_s"].get<double>());
  });
  json manifest = first;
  manifest.erase("files");
  manifest["cases"] = json::array();
  for (const auto& [index, c] : cases) {
    manifest["cases"].push_back(c);
    ++sum.cases;
    if (c["status"] != "ok") ++sum.failed;
  }
  manifest["cost"] = cost;
  manifest["shard"] = {{"merged_from", shards.size()}};
  manifest["numerics_wall_s"] = sum.numerics_wall_s;
  if (!cost.empty()) io::write_file(dir / io::run_folder::kCost, io::run_folder::cost_csv(json(cost)));
  io::write_file(dir / "run.log", log);
  io::write_file(dir / "manifest.json", manifest.dump(2) + "\n");
  io::write_file(dir / "findings.json", claims::evaluate_run(dir).dump(2) + "\n");
  return sum;
}

}  // namespace talus::runner

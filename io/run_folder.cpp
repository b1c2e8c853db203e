// The run folder's files (see run_folder.h and docs/LAYOUT.md).
#include "io/run_folder.h"

#include <algorithm>
#include <charconv>

namespace talus::io::run_folder {

using nlohmann::json;

namespace {
// the shortest of 10 significant digits, as the rest of the run folder's numbers
std::string num10(double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 10);
  return std::string(buf, r.ptr);
}
}  // namespace

std::string case_dir(const std::string& study, const std::string& id) { return study + "/" + id; }

std::vector<CostRow> parse_cost_csv(const std::string& text, const std::string& file_name) {
  std::vector<std::vector<std::string>> lines;
  size_t pos = 0;
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    std::vector<std::string> f;
    size_t a = 0;
    for (size_t b; (b = line.find(',', a)) != std::string::npos; a = b + 1) f.push_back(line.substr(a, b - a));
    f.push_back(line.substr(a));
    lines.push_back(std::move(f));
  }
  std::vector<CostRow> rows;
  if (lines.empty()) return rows;
  const auto& head = lines[0];
  auto col = [&](const std::string& n) {
    auto it = std::find(head.begin(), head.end(), n);
    return it == head.end() ? -1 : static_cast<int>(it - head.begin());
  };
  const int is = col("study"), ic = col("case"), ih = col("horizon_s"), ist = col("status");
  if (is < 0 || ic < 0 || ih < 0 || ist < 0)
    throw ConfigError(file_name + ":1: expected the columns study,case,horizon_s,...,status");
  for (size_t k = 1; k < lines.size(); ++k) {
    const auto& f = lines[k];
    if (f.size() != head.size())
      throw ConfigError(file_name + ":" + std::to_string(k + 1) + ": expected " + std::to_string(head.size()) +
                        " cells, got " + std::to_string(f.size()));
    CostRow r;
    r.study = f[static_cast<size_t>(is)];
    r.id = f[static_cast<size_t>(ic)];
    r.status = f[static_cast<size_t>(ist)];
    for (size_t j = 0; j < f.size(); ++j) {
      if (static_cast<int>(j) == is || static_cast<int>(j) == ic || static_cast<int>(j) == ist || f[j].empty()) continue;
      size_t used = 0;
      double v = 0.0;
      try {
        v = std::stod(f[j], &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != f[j].size())
        throw ConfigError(file_name + ":" + std::to_string(k + 1) + ": column " + head[j] + ": expected a number, got \"" + f[j] + "\"");
      if (static_cast<int>(j) == ih) r.horizon_s = v;
      else r.counters[head[j]] = v;
    }
    rows.push_back(std::move(r));
  }
  return rows;
}

std::vector<CostRow> read_cost_csv(const std::filesystem::path& file) { return parse_cost_csv(read_file(file), file.string()); }

std::string cost_csv(const json& cost) {
  std::string out = "study,case,horizon_s,nfe,nfe_ls,nsteps,nje,netf,nni,nncf,wall_s,status\n";
  for (const auto& e : cost) {
    const json& k = e["counters"];
    out += e["study"].get<std::string>() + "," + e["case"].get<std::string>() + "," + num10(e["horizon_s"].get<double>());
    for (const char* f : {"nfe", "nfe_ls", "nsteps", "nje", "netf", "nni", "nncf"}) {
      out += ',';
      out += std::to_string(k[f].get<long>());
    }
    out += ',';
    out += num10(e["wall_s"].get<double>());
    out += ',';
    out += e["status"].get<std::string>();
    out += '\n';
  }
  return out;
}

Table read_timeseries(const std::filesystem::path& run_dir, const std::string& case_dir) {
  return read_csv(run_dir / case_dir / kTimeseries);
}

}  // namespace talus::io::run_folder

// The run folder's files (see run_folder.h and docs/LAYOUT.md).
#include "io/run_folder.h"

#include <algorithm>
#include <charconv>
#include <limits>
#include <set>

namespace talus::io::run_folder {

namespace fs = std::filesystem;
using nlohmann::json;
using Ptr = nlohmann::json::json_pointer;

namespace {
// the shortest of 10 significant digits, as the rest of the run folder's numbers
std::string num10(double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 10);
  return std::string(buf, r.ptr);
}
}  // namespace

namespace {
std::string shortest(double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}
// one CSV cell (RFC 4180 quoting where needed)
std::string cell(const json& v) {
  std::string s;
  if (v.is_null()) return "";
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_integer()) return std::to_string(v.get<long long>());
  if (v.is_number()) return shortest(v.get<double>());
  s = v.is_string() ? v.get<std::string>() : v.dump();
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}
std::vector<std::string> strings(const json& v) {
  std::vector<std::string> out;
  if (v.is_array())
    for (const auto& x : v) out.push_back(x.is_string() ? x.get<std::string>() : x.dump());
  return out;
}
const char* const kCounters[] = {"nfe", "nfe_ls", "nsteps", "nje", "netf", "nni", "nncf"};
}  // namespace

std::vector<SweepColumns> sweep_columns(const json& manifest) {
  std::vector<SweepColumns> out;
  if (!manifest.is_object() || !manifest.contains("sweeps") || !manifest["sweeps"].is_object()) return out;
  for (auto it = manifest["sweeps"].begin(); it != manifest["sweeps"].end(); ++it) {
    SweepColumns c;
    c.study = it.key();
    const json& v = it.value();
    if (!v.is_object()) continue;
    c.design = v.value("design", "");
    c.parameters = strings(v.value("parameters", json()));
    c.metrics = strings(v.value("metrics", json()));
    c.claims = strings(v.value("claims", json()));
    c.factors = strings(v.value("factors", json()));
    c.log_parameters = strings(v.value("log_parameters", json()));
    out.push_back(std::move(c));
  }
  return out;
}

std::string sweep_csv(const json& manifest, const SweepColumns& sc) {
  const bool oat = sc.design == "one_at_a_time";
  std::string out = "study,case,sample,factor";
  if (oat) out += ",varied";
  for (const auto& p : sc.parameters) out += "," + cell(p);
  for (const auto& m : sc.metrics) out += "," + cell(m);
  for (const auto& c : sc.claims) out += "," + cell("claim." + c);
  out += ",status";
  for (const char* k : kCounters) out += std::string(",") + k;
  out += ",wall_s\n";
  for (const json& e : manifest.value("cases", json::array())) {
    if (!e.is_object() || e.value("study", "") != sc.study || !e.contains("sweep")) continue;
    const json& sw = e["sweep"];
    auto get = [](const json& o, const std::string& k) { return o.is_object() && o.contains(k) ? o[k] : json(); };
    out += cell(e["study"]) + "," + cell(e["case"]) + "," + cell(get(sw, "sample")) + "," + cell(get(sw, "factor"));
    if (oat) out += "," + cell(get(sw, "varied"));
    for (const auto& p : sc.parameters) out += "," + cell(get(get(sw, "parameters"), p));
    for (const auto& m : sc.metrics) out += "," + cell(get(get(sw, "metrics"), m));
    for (const auto& c : sc.claims) out += "," + cell(get(get(sw, "claims"), c));
    out += "," + cell(get(e, "status"));
    for (const char* k : kCounters) out += "," + cell(get(get(e, "counters"), k));
    out += "," + cell(get(e, "wall_s")) + "\n";
  }
  return out;
}

void write_sweep_tables(const fs::path& dir, const json& manifest) {
  for (const SweepColumns& sc : sweep_columns(manifest)) {
    fs::create_directories(dir / sc.study);
    write_file(dir / sc.study / kSweep, sweep_csv(manifest, sc));
  }
}

SweepTable read_sweep(const fs::path& root, const SweepColumns& sc) {
  const fs::path file = root / sc.study / kSweep;
  const TextTable t = parse_text_csv(read_file(file), file.string());
  SweepTable out;
  out.columns = sc;
  auto col = [&](const std::string& name) {
    const int c = t.column(name);
    if (c < 0) throw ConfigError(file.string() + ":1: expected a column " + name);
    return static_cast<size_t>(c);
  };
  const size_t ic = col("case"), is = col("sample"), ifa = col("factor"), ist = col("status"), iw = col("wall_s");
  const int iv = t.column("varied");
  std::vector<size_t> ip, im, icl;
  for (const auto& p : sc.parameters) ip.push_back(col(p));
  for (const auto& m : sc.metrics) im.push_back(col(m));
  for (const auto& c : sc.claims) icl.push_back(col("claim." + c));
  auto number = [&](const std::vector<std::string>& row, size_t c) {
    double v = std::numeric_limits<double>::quiet_NaN();
    if (!row[c].empty() && !parse_number(row[c], v)) v = std::numeric_limits<double>::quiet_NaN();
    return v;
  };
  for (size_t k = 0; k < t.rows.size(); ++k) {
    const auto& f = t.rows[k];
    SweepRow r;
    r.case_id = f[ic];
    r.factor = f[ifa];
    r.status = f[ist];
    if (iv >= 0) r.varied = f[static_cast<size_t>(iv)];
    double s = 0;
    if (!parse_number(f[is], s)) throw ConfigError(file.string() + ":" + std::to_string(t.lines[k]) + ": sample: expected a number, got \"" + f[is] + "\"");
    r.sample = static_cast<long>(s);
    for (size_t c : ip) r.parameters.push_back(number(f, c));
    for (size_t c : im) r.metrics.push_back(number(f, c));
    for (size_t c : icl) r.claims.push_back(f[c] == "true" ? 1 : f[c] == "false" ? 0 : -1);
    r.wall_s = number(f, iw);
    for (const char* kc : kCounters)
      if (const int c = t.column(kc); c >= 0) r.counters[kc] = number(f, static_cast<size_t>(c));
    out.rows.push_back(std::move(r));
  }
  return out;
}

std::string case_dir(const std::string& study, const std::string& id) { return study + "/" + id; }

std::vector<CostRow> parse_cost_csv(const std::string& text, const std::string& file_name) {
  std::vector<CostRow> rows;
  if (text.find_first_not_of("\r\n") == std::string::npos) return rows;  // an empty cost table
  const TextTable t = parse_text_csv(text, file_name);
  const int is = t.column("study"), ic = t.column("case"), ih = t.column("horizon_s"), ist = t.column("status");
  if (is < 0 || ic < 0 || ih < 0 || ist < 0)
    throw ConfigError(file_name + ":1: expected the columns study,case,horizon_s,...,status");
  for (size_t k = 0; k < t.rows.size(); ++k) {
    const auto& f = t.rows[k];
    CostRow r;
    r.study = f[static_cast<size_t>(is)];
    r.id = f[static_cast<size_t>(ic)];
    r.status = f[static_cast<size_t>(ist)];
    for (size_t j = 0; j < f.size(); ++j) {
      const int jj = static_cast<int>(j);
      if (jj == is || jj == ic || jj == ist || f[j].empty()) continue;
      double v = 0.0;
      if (!parse_number(f[j], v))
        throw ConfigError(file_name + ":" + std::to_string(t.lines[k]) + ": column " + t.columns[j] +
                          ": expected a number, got \"" + f[j] + "\"");
      if (jj == ih) r.horizon_s = v;
      else r.counters[t.columns[j]] = v;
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

Storage read_storage(const fs::path& file) {
  const std::string text = read_file(file);
  Storage s;
  size_t pos = 0;
  bool ended = false;
  while (pos < text.size()) {
    size_t e = text.find('\n', pos);
    if (e == std::string::npos) e = text.size();
    std::string line = text.substr(pos, e - pos);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    pos = e + 1;
    if (line == "endheader") {
      ended = true;
      break;
    }
    s.header.push_back(std::move(line));
  }
  if (!ended) throw ConfigError(file.string() + ": no \"endheader\" line (not an OpenSim storage file)");
  std::string body = text.substr(std::min(pos, text.size()));
  std::replace(body.begin(), body.end(), '\t', ',');
  s.table = parse_csv(body, file.string() + " (after endheader)");
  if (s.table.column("time") < 0) throw ConfigError(file.string() + ": no \"time\" column after endheader");
  return s;
}

const CaseEntry* RunFolder::find(const std::string& id) const {
  for (const auto& c : cases)
    if (c.id == id) return &c;
  return nullptr;
}

RunFolder read_run_folder(const fs::path& root) {
  std::error_code ec;
  if (!fs::is_directory(root, ec)) throw MissingInputError(root.string() + ": no such run folder");
  RunFolder rf;
  rf.root = root;
  rf.manifest = JsonDoc::load(root / kManifest);
  const json& m = rf.manifest.root();
  auto bad = [&](const Ptr& p, const std::string& what) { throw ConfigError(rf.manifest.where(p) + ": " + what); };
  if (!m.is_object()) bad(Ptr(""), std::string("expected an object, got ") + m.type_name());
  if (!m.contains("cases")) bad(Ptr(""), "expected a \"cases\" array, got none");
  if (!m["cases"].is_array()) bad(Ptr("/cases"), std::string("expected an array, got ") + m["cases"].type_name());
  std::set<std::string> seen;
  for (size_t i = 0; i < m["cases"].size(); ++i) {
    const Ptr p = Ptr("/cases") / i;
    const json& e = m["cases"][i];
    if (!e.is_object()) bad(p, std::string("expected an object, got ") + e.type_name());
    for (const char* k : {"study", "case"})
      if (!e.contains(k) || !e[k].is_string() || e[k].get<std::string>().empty())
        bad(p / k, "expected a non-empty string");
    CaseEntry c;
    c.id = case_dir(e["study"].get<std::string>(), e["case"].get<std::string>());
    c.dir = c.id;
    if (e.contains("dir")) {
      if (!e["dir"].is_string()) bad(p / "dir", std::string("expected a string, got ") + e["dir"].type_name());
      c.dir = e["dir"].get<std::string>();
    }
    fs::path d(c.dir);
    bool escapes = d.empty() || d.is_absolute();
    for (const auto& part : d)
      if (part == "..") escapes = true;
    if (escapes) bad(p / "dir", "expected a folder inside the run folder, got \"" + c.dir + "\"");
    if (!seen.insert(c.id).second) bad(p, "case " + c.id + " listed twice");
    c.status = e.contains("status") && e["status"].is_string() ? e["status"].get<std::string>() : "";
    if (e.contains("solver") && e["solver"].is_object()) {
      const json& s = e["solver"];
      if (s.contains("rtol") && s["rtol"].is_number() && s.contains("atol") && s["atol"].is_number()) {
        c.solver_rtol = s["rtol"].get<double>();
        c.solver_atol = s["atol"].get<double>();
        if (!(c.solver_rtol >= 0) || !(c.solver_atol >= 0)) bad(p / "solver", "expected rtol, atol >= 0");
        c.has_solver = true;
      }
    }
    c.entry = e;
    c.ptr = p;
    rf.cases.push_back(std::move(c));
  }
  return rf;
}

std::vector<std::string> files_below(const fs::path& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    const fs::path rel = it->path().lexically_relative(dir);
    const std::string first = rel.begin()->string();
    if (it.depth() == 0 && !first.empty() && first[0] == '.') {
      if (it->is_directory(ec)) it.disable_recursion_pending();
      continue;  // RUN/.check/, staging folders of an unfinished run
    }
    const fs::file_type type = it->symlink_status(ec).type();
    if (type == fs::file_type::regular || type == fs::file_type::symlink) out.push_back(rel.generic_string());
  }
  if (ec) throw MissingInputError("cannot list " + dir.string() + ": " + ec.message());
  std::sort(out.begin(), out.end());
  return out;
}

FileSets split_files(const RunFolder& rf) {
  FileSets s;
  const std::vector<std::string> all = files_below(rf.root);
  for (const auto& c : rf.cases) s.by_case[c.id];
  for (const auto& f : all) {
    const CaseEntry* owner = nullptr;
    for (const auto& c : rf.cases) {
      const std::string prefix = fs::path(c.dir).lexically_normal().generic_string() + "/";
      if (f.compare(0, prefix.size(), prefix) == 0 && (!owner || prefix.size() > owner->dir.size() + 1)) owner = &c;
    }
    if (owner) {
      const std::string prefix = fs::path(owner->dir).lexically_normal().generic_string() + "/";
      s.by_case[owner->id].push_back(f.substr(prefix.size()));
    } else {
      s.run.push_back(f);
    }
  }
  return s;
}

bool is_talus_folder(const fs::path& dir, std::string* why) {
  auto no = [&](const std::string& w) {
    if (why) *why = w;
    return false;
  };
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(dir, ec);
  if (!fs::exists(st)) return true;
  if (fs::is_symlink(st)) return no("is a symbolic link");
  if (!fs::is_directory(st)) return no("exists and is not a folder");
  if (fs::is_empty(dir, ec) && !ec) return true;
  if (!fs::is_regular_file(fs::symlink_status(dir / kManifest, ec)))
    return no(std::string("holds files but no ") + kManifest + ": not a talus run or baseline");
  try {
    const JsonDoc m = JsonDoc::load(dir / kManifest);
    const json& r = m.root();
    if (r.is_object() && r.contains("program") && r["program"].is_object() && r["program"].value("name", "") == "talus")
      return true;
  } catch (const Error& e) {
    return no(std::string("holds a ") + kManifest + " that talus cannot read (" + e.what() + ")");
  }
  return no(std::string("holds a ") + kManifest + " not written by talus (no \"program\": {\"name\": \"talus\"})");
}

void record_experiment(const fs::path& root, const std::string& file, const std::string& name, const std::string& sha256) {
  const fs::path manifest = root / kManifest;
  json m = JsonDoc::load(manifest).root();
  if (!m.is_object()) throw ConfigError(manifest.string() + ":1:1: /: expected an object, got " + std::string(m.type_name()));
  m["experiment"] = {{"file", file}, {"name", name}, {"sha256", sha256}};
  write_file(manifest, m.dump(2) + "\n");
}

}  // namespace talus::io::run_folder

// Reading a run folder for the checker (see run_folder.h).
#include "check/run_folder.h"

#include <algorithm>
#include <set>

#include "io/errors.h"

namespace talus::check {
namespace fs = std::filesystem;
using nlohmann::json;
using Ptr = nlohmann::json::json_pointer;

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
  rf.manifest = load_json(root / "manifest.json");
  const json& m = rf.manifest.root;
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
    c.id = e["study"].get<std::string>() + "/" + e["case"].get<std::string>();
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

}  // namespace talus::check

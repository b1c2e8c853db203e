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

std::vector<std::string> comparable_files(const fs::path& case_dir) {
  std::vector<std::string> out;
  std::error_code ec;
  if (!fs::is_directory(case_dir, ec)) return out;
  for (const char* f : {"timeseries.csv", "model.json", "video.webm", "video.mp4"})
    if (fs::exists(case_dir / f, ec)) out.push_back(f);
  std::vector<std::string> pngs;
  for (auto it = fs::recursive_directory_iterator(case_dir, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    if (it->is_regular_file(ec) && it->path().extension() == ".png")
      pngs.push_back(it->path().lexically_relative(case_dir).generic_string());
  }
  std::sort(pngs.begin(), pngs.end());
  out.insert(out.end(), pngs.begin(), pngs.end());
  return out;
}

}  // namespace talus::check

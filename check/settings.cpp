// Check-file parsing and the tolerance of each time-series column (see checker.h).
#include <algorithm>
#include <cmath>
#include <set>

#include "check/checker.h"
#include "check/files.h"
#include "io/errors.h"

namespace talus::check {
namespace fs = std::filesystem;
using nlohmann::json;
using Ptr = nlohmann::json::json_pointer;

namespace {
const std::set<std::string> kClasses = {"positions", "velocities",  "accelerations", "angles",
                                        "energy",    "diagnostics", "moments",       "other"};

struct Reader {
  const Json& doc;
  [[noreturn]] void fail(const Ptr& p, const std::string& what) const {
    throw ConfigError(doc.where(p) + ": " + what);
  }
  static std::string type_of(const json& v) {
    if (v.is_number_integer() || v.is_number_unsigned()) return "an integer";
    if (v.is_number()) return "a number";
    return std::string("a ") + v.type_name();
  }
  const json& object(const json& v, const Ptr& p, const std::set<std::string>& keys) const {
    if (!v.is_object()) fail(p, "expected an object, got " + type_of(v));
    for (auto it = v.begin(); it != v.end(); ++it)
      if (!keys.empty() && !keys.count(it.key())) {
        std::string known;
        for (const auto& k : keys) known += (known.empty() ? "" : ", ") + k;
        fail(p / it.key(), "unknown key \"" + it.key() + "\" (expected one of: " + known + ")");
      }
    return v;
  }
  double number(const json& v, const Ptr& p, double lo, double hi) const {
    if (!v.is_number()) fail(p, "expected a number, got " + type_of(v));
    double x = v.get<double>();
    if (!(x >= lo && x <= hi)) fail(p, "expected a number in [" + fmt(lo) + ", " + fmt(hi) + "], got " + fmt(x));
    return x;
  }
  int integer(const json& v, const Ptr& p, int lo, int hi) const {
    if (!v.is_number_integer() && !v.is_number_unsigned()) fail(p, "expected an integer, got " + type_of(v));
    long long x = v.get<long long>();
    if (x < lo || x > hi) fail(p, "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + std::to_string(x));
    return static_cast<int>(x);
  }
  static std::string fmt(double x) {
    char b[64];
    std::snprintf(b, sizeof b, "%g", x);
    return b;
  }
  TolOverride tol(const json& v, const Ptr& p) const {
    object(v, p, {"rtol", "atol"});
    TolOverride t;
    if (v.contains("rtol")) t.rtol = number(v["rtol"], p / "rtol", 0, 1e30);
    if (v.contains("atol")) t.atol = number(v["atol"], p / "atol", 0, 1e30);
    return t;
  }
};
}  // namespace

namespace {
Settings parse(const Json& doc) {
  {
    const json& root = doc.root;
    Reader r{doc};
    Settings s;
    const Ptr top("");
    r.object(root, top, {"timeseries", "counters", "images"});
    if (root.contains("timeseries")) {
      const Ptr p = top / "timeseries";
      const json& ts = r.object(root["timeseries"], p,
                                {"solver_factor", "rtol_floor", "atol_floor", "diagnostics_atol", "time_match", "classes", "columns"});
      if (ts.contains("solver_factor")) s.solver_factor = r.number(ts["solver_factor"], p / "solver_factor", 0, 1e30);
      if (ts.contains("rtol_floor")) s.rtol_floor = r.number(ts["rtol_floor"], p / "rtol_floor", 0, 1e30);
      if (ts.contains("atol_floor")) s.atol_floor = r.number(ts["atol_floor"], p / "atol_floor", 0, 1e30);
      if (ts.contains("diagnostics_atol")) s.diagnostics_atol = r.number(ts["diagnostics_atol"], p / "diagnostics_atol", 0, 1e30);
      if (ts.contains("time_match")) s.time_match = r.number(ts["time_match"], p / "time_match", 0, 1);
      if (ts.contains("classes")) {
        const json& c = r.object(ts["classes"], p / "classes", kClasses);
        for (auto it = c.begin(); it != c.end(); ++it) s.classes[it.key()] = r.tol(it.value(), p / "classes" / it.key());
      }
      if (ts.contains("columns")) {
        const json& c = r.object(ts["columns"], p / "columns", {});
        for (auto it = c.begin(); it != c.end(); ++it) {
          if (it.key() == "t") r.fail(p / "columns" / "t", "\"t\" is the matching key, not a compared column (see time_match)");
          s.columns[it.key()] = r.tol(it.value(), p / "columns" / it.key());
        }
      }
    }
    if (root.contains("counters")) {
      const Ptr p = top / "counters";
      const json& c = r.object(root["counters"], p, {"warn", "fail"});
      if (c.contains("warn")) s.counter_warn = r.number(c["warn"], p / "warn", 0, 1e9);
      if (c.contains("fail")) s.counter_fail = r.number(c["fail"], p / "fail", 0, 1e9);
      if (s.counter_warn > s.counter_fail)
        r.fail(p / "warn", "expected warn <= fail, got warn " + Reader::fmt(s.counter_warn) + " > fail " + Reader::fmt(s.counter_fail));
    }
    if (root.contains("images")) {
      const Ptr p = top / "images";
      const json& c = r.object(root["images"], p, {"channel_tolerance", "max_bad_fraction", "video_frames"});
      if (c.contains("channel_tolerance")) s.channel_tolerance = r.integer(c["channel_tolerance"], p / "channel_tolerance", 0, 255);
      if (c.contains("max_bad_fraction")) s.max_bad_fraction = r.number(c["max_bad_fraction"], p / "max_bad_fraction", 0, 1);
      if (c.contains("video_frames")) s.video_frames = r.integer(c["video_frames"], p / "video_frames", 0, 1000);
    }
    return s;
  }
}
}  // namespace

Settings parse_settings(const json& root, const std::string& file) { return parse(Json{root, file, {}}); }

Settings load_settings(const fs::path& file) { return parse(load_json(file)); }

std::string column_class(const std::string& c) {
  if (c == "x" || c == "y" || c == "z") return "positions";
  if (c == "vx" || c == "vy" || c == "vz") return "velocities";
  if (c == "ax" || c == "ay" || c == "az") return "accelerations";
  if (c.size() > 4 && c.compare(c.size() - 4, 4, "_deg") == 0) return "angles";
  auto ends = [&](const char* u) { const std::string s(u); return c.size() > s.size() && c.compare(c.size() - s.size(), s.size(), s) == 0; };
  if (c == "energy" || c == "kinetic" || c == "potential" || c == "energy_balance" || ends("_J") || ends("_W"))
    return "energy";
  if (c == "constraint_norm" || c == "euler_norm_dev") return "diagnostics";
  if (ends("_N_m")) return "moments";
  return "other";
}

Tolerance tolerance_for(const Settings& s, const std::string& column, double solver_rtol, double solver_atol) {
  Tolerance t;
  t.cls = column_class(column);
  if (t.cls == "diagnostics") {
    t.rtol = 0;
    t.atol = std::max(s.solver_factor * solver_atol, s.diagnostics_atol);
  } else {
    t.rtol = std::max(s.solver_factor * solver_rtol, s.rtol_floor);
    t.atol = std::max(s.solver_factor * solver_atol, s.atol_floor);
  }
  auto apply = [&t](const TolOverride& o) {
    if (o.rtol) t.rtol = *o.rtol;
    if (o.atol) t.atol = *o.atol;
  };
  if (auto it = s.classes.find(t.cls); it != s.classes.end()) apply(it->second);
  if (auto it = s.columns.find(column); it != s.columns.end()) apply(it->second);
  return t;
}

}  // namespace talus::check

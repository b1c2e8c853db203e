// Terminal summary, check.json and check.html of `talus check` (see report.h).
#include "check/report.h"

#include <cmath>
#include <cstdio>
#include <ostream>

#include "check/files.h"

namespace talus::check {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {
json opt_num(const std::optional<double>& v) {
  if (!v || !std::isfinite(*v)) return nullptr;
  return *v;
}
json finite(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

std::string esc(const std::string& s) {
  std::string o;
  o.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}
std::string g(double x) {
  if (!std::isfinite(x)) return std::isnan(x) ? "nan" : "inf";
  char b[64];
  std::snprintf(b, sizeof b, "%.6g", x);
  return b;
}
std::string overall(const Result& r) { return r.fails() ? "fail" : r.warnings() ? "warn" : "pass"; }
}  // namespace

json to_json(const Result& r, const Options& o) {
  json j;
  j["run"] = o.run_dir.generic_string();
  j["baseline"] = o.baseline_dir.generic_string();
  j["check_file"] = o.check_file ? json(o.check_file->generic_string()) : json(nullptr);
  j["result"] = overall(r);
  j["exit_code"] = r.exit_code;
  j["failures"] = r.fails();
  j["warnings"] = r.warnings();
  j["cases"] = json::array();
  for (const auto& c : r.cases) j["cases"].push_back({{"case", c.case_id}, {"status", c.status}, {"worst", c.worst}});
  j["differences"] = json::array();
  for (const auto& d : r.differences) {
    json e = {{"severity", d.severity}, {"kind", d.kind}, {"case", d.case_id}, {"file", d.file}, {"message", d.message}};
    if (!d.column.empty()) e["column"] = d.column;
    if (d.time) e["time"] = opt_num(d.time);
    if (d.a) e["a"] = opt_num(d.a);
    if (d.b) e["b"] = opt_num(d.b);
    if (d.abs_diff) e["abs_diff"] = opt_num(d.abs_diff);
    if (d.allowed) e["allowed"] = opt_num(d.allowed);
    if (d.bad_pixels) e["bad_pixels"] = *d.bad_pixels;
    if (d.total_pixels) e["total_pixels"] = *d.total_pixels;
    if (d.frame) e["frame"] = *d.frame;
    j["differences"].push_back(std::move(e));
  }
  j["timeseries"] = json::array();
  for (const auto& c : r.columns)
    j["timeseries"].push_back({{"case", c.case_id}, {"file", c.file}, {"column", c.column}, {"class", c.cls},
                               {"rtol", c.rtol}, {"atol", c.atol}, {"compared", c.compared},
                               {"violations", c.violations}, {"pass", c.pass},
                               {"worst", {{"time", finite(c.time)}, {"a", finite(c.a)}, {"b", finite(c.b)},
                                          {"abs_diff", finite(c.abs_diff)}, {"allowed", finite(c.allowed)},
                                          {"ratio", finite(c.ratio)}}}});
  j["images"] = json::array();
  for (const auto& im : r.images) {
    json e = {{"case", im.case_id}, {"file", im.file}, {"width", im.width}, {"height", im.height},
              {"bad_pixels", im.bad}, {"total_pixels", im.total}, {"max_channel_diff", im.max_channel_diff},
              {"pass", im.pass}};
    if (im.frame >= 0) e["frame"] = im.frame;
    if (!im.actual.empty()) e["written"] = {{"actual", im.actual}, {"expected", im.expected}, {"diff", im.diff}};
    j["images"].push_back(std::move(e));
  }
  return j;
}

void print_summary(const Result& r, const Options& o, std::ostream& out) {
  out << "talus check " << o.run_dir.string() << " --baseline " << o.baseline_dir.string() << "\n";
  size_t w = 4;
  for (const auto& c : r.cases) w = std::max(w, c.case_id.size());
  char line[256];
  std::snprintf(line, sizeof line, "%-*s  %-6s  %s\n", static_cast<int>(w), "case", "result", "worst item");
  out << line;
  int pass = 0, warn = 0, fail = 0;
  for (const auto& c : r.cases) {
    (c.status == "fail" ? fail : c.status == "warn" ? warn : pass)++;
    std::string st = c.status == "fail" ? "FAIL" : c.status;
    std::snprintf(line, sizeof line, "%-*s  %-6s  ", static_cast<int>(w), c.case_id.c_str(), st.c_str());
    out << line << c.worst << "\n";
  }
  out << r.cases.size() << " rows: " << pass << " pass, " << warn << " warn, " << fail << " fail; " << r.fails()
      << " failure(s), " << r.warnings() << " warning(s), " << r.columns.size() << " columns and " << r.images.size()
      << " images compared\n";
  const size_t kMax = 40;
  for (const char* sev : {"fail", "warn", "info"}) {
    size_t n = 0, total = 0;
    for (const auto& d : r.differences)
      if (d.severity == sev) ++total;
    if (!total) continue;
    out << (std::string(sev) == "fail" ? "failures" : std::string(sev) == "warn" ? "warnings" : "notes") << ":\n";
    for (const auto& d : r.differences) {
      if (d.severity != sev) continue;
      if (n++ < kMax) out << "  " << d.message << "\n";
    }
    if (total > kMax) out << "  ... " << (total - kMax) << " more in check.json\n";
  }
  if (o.write_outputs)
    out << "report: " << (o.run_dir / "check.json").string() << ", " << (o.run_dir / "check.html").string() << "\n";
  out << "result: " << (r.fails() ? "differences (exit 1)" : r.warnings() ? "same within tolerance, with warnings (exit 0)" : "same within tolerance (exit 0)") << "\n";
}

std::string html_report(const Result& r, const Options& o) {
  std::string h;
  h += "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>talus check: " + esc(overall(r)) +
       "</title>\n<style>\n"
       "body{font-family:sans-serif;margin:1.5em;color:#222}table{border-collapse:collapse;margin:0.5em 0 1.5em}"
       "td,th{border:1px solid #ccc;padding:2px 6px;font-size:13px;text-align:left;vertical-align:top}"
       "th{background:#eee}.pass{color:#176b17}.warn{color:#9a6a00}.fail{color:#b00020;font-weight:bold}"
       ".info{color:#555}figure{display:inline-block;margin:4px}figcaption{font-size:12px}"
       "img{max-width:420px;border:1px solid #999;image-rendering:pixelated}code{font-size:12px}\n"
       "</style></head><body>\n";
  h += "<h1>talus check: <span class=\"" + overall(r) + "\">" + esc(overall(r)) + "</span></h1>\n";
  h += "<p>run <code>" + esc(o.run_dir.generic_string()) + "</code>, baseline <code>" +
       esc(o.baseline_dir.generic_string()) + "</code>" +
       (o.check_file ? ", check file <code>" + esc(o.check_file->generic_string()) + "</code>" : std::string()) + ". " +
       std::to_string(r.fails()) + " failure(s), " + std::to_string(r.warnings()) + " warning(s); exit code " +
       std::to_string(r.exit_code) + ".</p>\n";

  h += "<h2>Cases</h2>\n<table><tr><th>case</th><th>result</th><th>worst item</th></tr>\n";
  for (const auto& c : r.cases)
    h += "<tr><td>" + esc(c.case_id) + "</td><td class=\"" + c.status + "\">" + esc(c.status) + "</td><td>" +
         esc(c.worst) + "</td></tr>\n";
  h += "</table>\n";

  h += "<h2>Differences</h2>\n";
  if (r.differences.empty()) {
    h += "<p>None.</p>\n";
  } else {
    h += "<table><tr><th>severity</th><th>kind</th><th>case</th><th>file</th><th>column</th><th>message</th></tr>\n";
    for (const auto& d : r.differences)
      h += "<tr><td class=\"" + d.severity + "\">" + esc(d.severity) + "</td><td>" + esc(d.kind) + "</td><td>" +
           esc(d.case_id) + "</td><td><code>" + esc(d.file) + "</code></td><td>" + esc(d.column) + "</td><td>" +
           esc(d.message) + "</td></tr>\n";
    h += "</table>\n";
  }

  bool any_triplet = false;
  for (const auto& im : r.images) any_triplet |= !im.actual.empty();
  if (any_triplet) {
    h += "<h2>Images that differ</h2>\n<p>actual (this run), expected (baseline), diff: red = a channel differs by "
         "more than the tolerance, yellow = differs within it.</p>\n";
    for (const auto& im : r.images) {
      if (im.actual.empty()) continue;
      std::string title = im.file + (im.frame >= 0 ? " frame " + std::to_string(im.frame) : std::string());
      char frac[64];
      std::snprintf(frac, sizeof frac, "%.3f%%", im.total ? 100.0 * double(im.bad) / double(im.total) : 0.0);
      h += "<h3>" + esc(im.case_id) + ": <code>" + esc(title) + "</code>: " + std::to_string(im.bad) + " of " +
           std::to_string(im.total) + " pixels bad (" + frac + ")</h3>\n<div>";
      for (const auto& [label, src] : {std::pair<std::string, std::string>{"actual", im.actual},
                                       {"expected", im.expected}, {"diff", im.diff}})
        h += "<figure><img src=\"" + esc(src) + "\" alt=\"" + label + "\"><figcaption>" + label + "</figcaption></figure>";
      h += "</div>\n";
    }
  }

  h += "<h2>Time series: worst deviation per column</h2>\n<table><tr><th>case</th><th>column</th><th>class</th>"
       "<th>rtol</th><th>atol</th><th>t</th><th>run</th><th>baseline</th><th>|a-b|</th><th>of allowed</th>"
       "<th>outside / compared</th></tr>\n";
  for (const auto& c : r.columns)
    h += "<tr><td>" + esc(c.case_id) + "</td><td>" + esc(c.column) + "</td><td>" + esc(c.cls) + "</td><td>" + g(c.rtol) +
         "</td><td>" + g(c.atol) + "</td><td>" + g(c.time) + "</td><td>" + g(c.a) + "</td><td>" + g(c.b) + "</td><td>" +
         g(c.abs_diff) + "</td><td class=\"" + (c.pass ? "pass" : "fail") + "\">" + g(c.ratio) + "</td><td>" +
         std::to_string(c.violations) + " / " + std::to_string(c.compared) + "</td></tr>\n";
  h += "</table>\n";

  h += "<h2>Images</h2>\n<table><tr><th>case</th><th>file</th><th>frame</th><th>size</th><th>bad pixels</th>"
       "<th>max channel diff</th><th>result</th></tr>\n";
  for (const auto& im : r.images)
    h += "<tr><td>" + esc(im.case_id) + "</td><td><code>" + esc(im.file) + "</code></td><td>" +
         (im.frame >= 0 ? std::to_string(im.frame) : std::string()) + "</td><td>" + std::to_string(im.width) + "x" +
         std::to_string(im.height) + "</td><td>" + std::to_string(im.bad) + " / " + std::to_string(im.total) +
         "</td><td>" + std::to_string(im.max_channel_diff) + "</td><td class=\"" + (im.pass ? "pass" : "fail") + "\">" +
         (im.pass ? "pass" : "fail") + "</td></tr>\n";
  h += "</table>\n</body></html>\n";
  return h;
}

void write_reports(const Result& r, const Options& o) {
  write_text(o.run_dir / "check.json", to_json(r, o).dump(1) + "\n");
  write_text(o.run_dir / "check.html", html_report(r, o));
}

}  // namespace talus::check

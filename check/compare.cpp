// The comparison of a run folder with a baseline (run_check, see checker.h).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <map>
#include <numeric>
#include <set>

#include "check/checker.h"
#include "check/files.h"
#include "check/image.h"
#include "check/report.h"
#include "check/run_folder.h"
#include "io/errors.h"

namespace talus::check {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
const char* const kCounters[] = {"nfe", "nfe_ls", "nsteps", "nje", "netf", "nni", "nncf"};

std::string num(double x) {
  char b[64];
  std::snprintf(b, sizeof b, "%.6e", x);
  return b;
}
std::string shortnum(double x) {
  char b[64];
  std::snprintf(b, sizeof b, "%.3g", x);
  return b;
}
std::string pct(double x) {
  char b[64];
  std::snprintf(b, sizeof b, "%.2f%%", 100.0 * x);
  return b;
}
std::string prefix(const std::string& case_id) { return case_id.empty() ? "run: " : case_id + ": "; }

// all the state of one comparison
struct Checker {
  const Options& opt;
  Settings settings;
  RunFolder run, base;
  Result result;
  fs::path out_dir;  // RUN/check, where image triplets go

  Difference& add(std::string severity, std::string kind, std::string case_id, std::string file, std::string message) {
    Difference d;
    d.severity = std::move(severity);
    d.kind = std::move(kind);
    d.case_id = std::move(case_id);
    d.file = std::move(file);
    d.message = prefix(d.case_id) + message;
    d.score = kInf;
    result.differences.push_back(std::move(d));
    return result.differences.back();
  }

  // --- manifest ------------------------------------------------------------------------
  void compare_counters(const json& a, const json& b, const std::string& case_id, const std::string& where,
                        const char* kind) {
    // the named counters first, then any other numeric counter of either side (bad_states, ...)
    std::vector<std::string> keys(std::begin(kCounters), std::end(kCounters));
    for (const json* side : {&b, &a})
      if (side->is_object())
        for (auto it = side->begin(); it != side->end(); ++it)
          if (it.value().is_number() && std::find(keys.begin(), keys.end(), it.key()) == keys.end()) keys.push_back(it.key());
    for (const std::string& key : keys) {
      const char* k = key.c_str();
      bool ha = a.is_object() && a.contains(k) && a[k].is_number();
      bool hb = b.is_object() && b.contains(k) && b[k].is_number();
      if (!ha && !hb) continue;
      if (ha != hb) {
        auto& d = add("fail", "missing_counter", case_id, "manifest.json",
                      "manifest.json " + where + "." + k + ": " + (ha ? "not in the baseline" : "missing in the run"));
        d.column = k;
        continue;
      }
      double va = a[k].get<double>(), vb = b[k].get<double>();
      double rel = vb != 0 ? std::fabs(va - vb) / std::fabs(vb) : (va == 0 ? 0.0 : kInf);
      if (rel <= settings.counter_warn) continue;
      const bool fail = rel > settings.counter_fail;
      char sign[80];
      if (std::isinf(rel)) std::snprintf(sign, sizeof sign, "from 0");
      else std::snprintf(sign, sizeof sign, "%+.1f%%", 100.0 * (va - vb) / std::fabs(vb));
      auto& d = add(fail ? "fail" : "warn", kind, case_id, "manifest.json",
                    "manifest.json " + where + "." + k + ": run " + shortnum(va) + ", baseline " + shortnum(vb) + " (" +
                        sign + "; warn above ±" + pct(settings.counter_warn) + ", fail above ±" +
                        pct(settings.counter_fail) + ")");
      d.column = k;
      d.a = va;
      d.b = vb;
      d.abs_diff = std::fabs(va - vb);
      d.score = settings.counter_fail > 0 ? rel / settings.counter_fail : kInf;
    }
  }

  // the "counters" object of a case or cost entry (or the named counters at its top level)
  static json counters_of(const json& entry) {
    if (entry.contains("counters") && entry["counters"].is_object()) return entry["counters"];
    json c = json::object();
    for (const char* k : kCounters)
      if (entry.is_object() && entry.contains(k)) c[k] = entry[k];
    return c;
  }

  void compare_cost() {
    auto entries = [](const json& m) {
      std::vector<std::pair<std::string, const json*>> out;
      if (!m.contains("cost") || !m["cost"].is_array()) return out;
      for (const auto& e : m["cost"]) {
        if (!e.is_object()) continue;
        std::string key = e.value("study", std::string("?")) + "/" + e.value("case", std::string("?"));
        if (e.contains("horizon_s") && e["horizon_s"].is_number()) key += " horizon " + shortnum(e["horizon_s"].get<double>()) + " s";
        out.emplace_back(key, &e);
      }
      return out;
    };
    auto ea = entries(run.manifest.root), eb = entries(base.manifest.root);
    std::map<std::string, const json*> ma(ea.begin(), ea.end()), mb(eb.begin(), eb.end());
    for (const auto& [key, e] : eb) {
      auto it = ma.find(key);
      if (it == ma.end()) {
        add("fail", "cost", "", "manifest.json", "manifest.json cost entry " + key + ": missing in the run");
        continue;
      }
      compare_counters(counters_of(*it->second), counters_of(*e), "", "cost[" + key + "]", "cost");
    }
    for (const auto& [key, e] : ea)
      if (!mb.count(key)) add("fail", "cost", "", "manifest.json", "manifest.json cost entry " + key + ": not in the baseline");
  }

  void compare_manifest_info() {
    const json& a = run.manifest.root;
    const json& b = base.manifest.root;
    auto info = [&](const json::json_pointer& p, const std::string& what) {
      json va = a.contains(p) ? a[p] : json(), vb = b.contains(p) ? b[p] : json();
      if (va != vb)
        add("info", "manifest", "", "manifest.json",
            "manifest.json " + p.to_string() + " (" + what + "): run " + va.dump() + ", baseline " + vb.dump()).column =
            p.to_string();
    };
    info(json::json_pointer("/program/version"), "program version");
    info(json::json_pointer("/experiment/sha256"), "experiment file");
    if (a.contains("libraries") && b.contains("libraries") && a["libraries"].is_object() && b["libraries"].is_object()) {
      std::set<std::string> keys;
      for (auto it = a["libraries"].begin(); it != a["libraries"].end(); ++it) keys.insert(it.key());
      for (auto it = b["libraries"].begin(); it != b["libraries"].end(); ++it) keys.insert(it.key());
      for (const auto& k : keys) info(json::json_pointer("/libraries") / k, "library version");
    }
    for (const char* k : {"gl_vendor", "gl_renderer", "gl_version"}) info(json::json_pointer("/render") / k, "renderer");
  }

  // --- time series -----------------------------------------------------------------------
  void compare_timeseries(const CaseEntry& ca, const CaseEntry& cb, const std::string& rel_a, const std::string& rel_b) {
    Csv A = load_csv(run.root / rel_a);
    Csv B = load_csv(base.root / rel_b);
    auto col = [](const Csv& c, const std::string& name) {
      auto it = std::find(c.columns.begin(), c.columns.end(), name);
      return it == c.columns.end() ? -1 : static_cast<int>(it - c.columns.begin());
    };
    const int ta = col(A, "t"), tb = col(B, "t");
    if (ta < 0) throw ConfigError((run.root / rel_a).string() + ":1: no \"t\" column");
    if (tb < 0) throw ConfigError((base.root / rel_b).string() + ":1: no \"t\" column");
    const std::string id = ca.id;
    for (const auto& c : B.columns)
      if (col(A, c) < 0) add("fail", "missing_column", id, rel_a, rel_a + ": column " + c + " missing in the run").column = c;
    for (const auto& c : A.columns)
      if (col(B, c) < 0) add("fail", "extra_column", id, rel_a, rel_a + ": column " + c + " not in the baseline").column = c;

    // match the reporting instants
    auto order = [](const Csv& c, int t) {
      std::vector<size_t> idx(c.rows.size());
      std::iota(idx.begin(), idx.end(), size_t{0});
      std::stable_sort(idx.begin(), idx.end(), [&](size_t i, size_t j) { return c.rows[i][t] < c.rows[j][t]; });
      return idx;
    };
    std::vector<size_t> ia = order(A, ta), ib = order(B, tb);
    std::vector<std::pair<size_t, size_t>> pairs;
    long long only_a = 0, only_b = 0;
    double first_a = 0, first_b = 0;
    size_t i = 0, j = 0;
    while (i < ia.size() || j < ib.size()) {
      if (i < ia.size() && j < ib.size()) {
        double x = A.rows[ia[i]][ta], y = B.rows[ib[j]][tb];
        if (std::fabs(x - y) <= settings.time_match) {
          pairs.emplace_back(ia[i++], ib[j++]);
          continue;
        }
        if (x < y) {
          if (only_a++ == 0) first_a = x;
          ++i;
        } else {
          if (only_b++ == 0) first_b = y;
          ++j;
        }
      } else if (i < ia.size()) {
        if (only_a++ == 0) first_a = A.rows[ia[i]][ta];
        ++i;
      } else {
        if (only_b++ == 0) first_b = B.rows[ib[j]][tb];
        ++j;
      }
    }
    if (only_a || only_b) {
      std::string m = rel_a + ": reporting instants differ:";
      if (only_b) m += " " + std::to_string(only_b) + " only in the baseline (first t=" + shortnum(first_b) + ")";
      if (only_a) m += std::string(only_b ? ";" : "") + " " + std::to_string(only_a) + " only in the run (first t=" + shortnum(first_a) + ")";
      auto& d = add("fail", "instants", id, rel_a, m);
      d.column = "t";
      d.time = only_b ? first_b : first_a;
    }

    for (size_t cbi = 0; cbi < B.columns.size(); ++cbi) {
      const std::string& name = B.columns[cbi];
      if (static_cast<int>(cbi) == tb) continue;
      const int cai = col(A, name);
      if (cai < 0) continue;
      Tolerance tol = tolerance_for(settings, name, cb.solver_rtol, cb.solver_atol);
      ColumnReport r;
      r.case_id = id;
      r.file = rel_a;
      r.column = name;
      r.cls = tol.cls;
      r.rtol = tol.rtol;
      r.atol = tol.atol;
      r.ratio = -1;
      for (const auto& [pa, pb] : pairs) {
        double a = A.rows[pa][cai], b = B.rows[pb][cbi];
        double allowed = tol.atol + tol.rtol * std::fabs(b);
        double d = std::fabs(a - b);
        double ratio;
        if (std::isnan(a) || std::isnan(b)) {
          ratio = (std::isnan(a) && std::isnan(b)) ? 0.0 : kInf;
          d = ratio == 0 ? 0.0 : kInf;
        } else {
          ratio = d == 0 ? 0.0 : (allowed > 0 ? d / allowed : kInf);
        }
        ++r.compared;
        if (d > allowed) ++r.violations;
        if (ratio > r.ratio) {
          r.ratio = ratio;
          r.time = B.rows[pb][tb];
          r.a = a;
          r.b = b;
          r.abs_diff = d;
          r.allowed = allowed;
        }
      }
      if (r.ratio < 0) r.ratio = 0;
      r.pass = r.violations == 0;
      if (!r.pass) {
        auto& d = add("fail", "value", id, rel_a,
                      rel_a + " column " + name + " at t=" + shortnum(r.time) + ": run " + num(r.a) + ", baseline " +
                          num(r.b) + ", |a-b| " + shortnum(r.abs_diff) + " > allowed " + shortnum(r.allowed) + " (rtol " +
                          shortnum(r.rtol) + ", atol " + shortnum(r.atol) + "); " + std::to_string(r.violations) + " of " +
                          std::to_string(r.compared) + " instants outside");
        d.column = name;
        d.time = r.time;
        d.a = r.a;
        d.b = r.b;
        d.abs_diff = r.abs_diff;
        d.allowed = r.allowed;
        d.score = r.ratio;
      }
      result.columns.push_back(std::move(r));
    }
  }

  // --- model.json ----------------------------------------------------------------------------
  static void json_diff(const json& a, const json& b, const std::string& ptr, std::vector<std::string>& out) {
    if (out.size() >= 5) return;
    if (a.is_number() && b.is_number()) {
      double x = a.get<double>(), y = b.get<double>();
      if (!(std::fabs(x - y) <= 1e-12 * std::max(std::fabs(x), std::fabs(y)))) out.push_back(ptr.empty() ? "/" : ptr);
      return;
    }
    if (a.type() != b.type()) {
      out.push_back(ptr.empty() ? "/" : ptr);
      return;
    }
    if (a.is_object()) {
      std::set<std::string> keys;
      for (auto it = a.begin(); it != a.end(); ++it) keys.insert(it.key());
      for (auto it = b.begin(); it != b.end(); ++it) keys.insert(it.key());
      for (const auto& k : keys) {
        std::string p = ptr + "/" + k;
        if (!a.contains(k) || !b.contains(k)) {
          if (out.size() < 5) out.push_back(p);
        } else {
          json_diff(a[k], b[k], p, out);
        }
      }
    } else if (a.is_array()) {
      if (a.size() != b.size()) {
        out.push_back((ptr.empty() ? "" : ptr) + " (length " + std::to_string(a.size()) + " vs " + std::to_string(b.size()) + ")");
        return;
      }
      for (size_t i = 0; i < a.size(); ++i) json_diff(a[i], b[i], ptr + "/" + std::to_string(i), out);
    } else if (a != b) {
      out.push_back(ptr.empty() ? "/" : ptr);
    }
  }

  void compare_model(const std::string& id, const std::string& rel_a, const std::string& rel_b) {
    Json a = load_json(run.root / rel_a), b = load_json(base.root / rel_b);
    std::vector<std::string> where;
    json_diff(a.root, b.root, "", where);
    if (where.empty()) return;
    std::string list;
    for (const auto& w : where) list += (list.empty() ? "" : ", ") + w;
    add("fail", "model", id, rel_a, rel_a + ": the resolved model differs at " + list).column = where.front();
  }

  // --- images ----------------------------------------------------------------------------------
  void compare_image(const std::string& id, const std::string& rel, const Image& a, const Image& b, int frame) {
    PixelStats s = compare_pixels(a, b, settings.channel_tolerance);
    ImageReport r;
    r.case_id = id;
    r.file = rel;
    r.frame = frame;
    r.width = b.width;
    r.height = b.height;
    r.bad = s.bad;
    r.total = s.total;
    r.max_channel_diff = s.max_channel_diff;
    r.pass = s.same_size && s.bad_fraction() <= settings.max_bad_fraction;
    const std::string what = frame < 0 ? rel : rel + " frame " + std::to_string(frame);
    if (!r.pass) {
      Difference* d;
      if (!s.same_size) {
        d = &add("fail", "image_size", id, rel,
                 what + ": size " + std::to_string(a.width) + "x" + std::to_string(a.height) + ", baseline " +
                     std::to_string(b.width) + "x" + std::to_string(b.height));
      } else {
        d = &add("fail", "image", id, rel,
                 what + ": " + std::to_string(s.bad) + " of " + std::to_string(s.total) + " pixels (" +
                     pct(s.bad_fraction()) + ") differ by more than " + std::to_string(settings.channel_tolerance) +
                     "/255 (fail above " + pct(settings.max_bad_fraction) + "), max channel difference " +
                     std::to_string(s.max_channel_diff) + "/255");
      }
      d->bad_pixels = s.bad;
      d->total_pixels = s.total;
      if (frame >= 0) d->frame = frame;
      d->score = settings.max_bad_fraction > 0 ? s.bad_fraction() / settings.max_bad_fraction : kInf;
      if (opt.write_outputs) {
        std::string stem = rel;
        if (frame >= 0) {
          char b2[32];
          std::snprintf(b2, sizeof b2, "-f%05d", frame);
          stem += b2;
        } else if (stem.size() > 4) {
          stem.resize(stem.size() - 4);  // .png
        }
        fs::path dst = out_dir / stem;
        fs::create_directories(dst.parent_path());
        auto write = [&](const Image& img, const char* suffix) {
          fs::path p = dst;
          p += suffix;
          write_text(p, encode_png(img));
          return p.lexically_relative(run.root).generic_string();
        };
        r.actual = write(a, "-actual.png");
        r.expected = write(b, "-expected.png");
        r.diff = write(s.same_size ? diff_image(a, b, settings.channel_tolerance) : diff_image(b, b, 255), "-diff.png");
      }
    }
    result.images.push_back(std::move(r));
  }

  void compare_video(const std::string& id, const std::string& rel_a, const std::string& rel_b) {
    const fs::path pa = run.root / rel_a, pb = base.root / rel_b;
    VideoSample va = sample_video(pa, settings.video_frames), vb = sample_video(pb, settings.video_frames);
    if (va.frame_count != vb.frame_count) {
      auto& d = add("fail", "video_frames", id, rel_a,
                    rel_a + ": " + std::to_string(va.frame_count) + " frames, baseline " + std::to_string(vb.frame_count));
      d.a = va.frame_count;
      d.b = vb.frame_count;
    }
    // the sampled frames present in both (all of them unless the frame counts differ)
    for (size_t kb = 0; kb < vb.indices.size(); ++kb) {
      auto it = std::find(va.indices.begin(), va.indices.end(), vb.indices[kb]);
      if (it == va.indices.end()) continue;
      compare_image(id, rel_a, va.frames[static_cast<size_t>(it - va.indices.begin())], vb.frames[kb], vb.indices[kb]);
    }
  }

  // --- one case ---------------------------------------------------------------------------------
  void compare_case(const CaseEntry& ca, const CaseEntry& cb) {
    const std::string id = ca.id;
    if (ca.status != cb.status)
      add("fail", "status", id, "manifest.json",
          "manifest.json status: run \"" + ca.status + "\", baseline \"" + cb.status + "\"");
    compare_counters(counters_of(ca.entry), counters_of(cb.entry), id, ca.ptr.to_string() + "/counters", "counter");
    std::vector<std::string> fa = comparable_files(run.root / ca.dir), fb = comparable_files(base.root / cb.dir);
    std::set<std::string> sa(fa.begin(), fa.end()), sb(fb.begin(), fb.end());
    auto rel_run = [&](const std::string& f) { return (fs::path(ca.dir) / f).generic_string(); };
    auto rel_base = [&](const std::string& f) { return (fs::path(cb.dir) / f).generic_string(); };
    for (const auto& f : fb)
      if (!sa.count(f)) add("fail", "missing_file", id, rel_run(f), rel_run(f) + ": missing in the run (the baseline has it)");
    for (const auto& f : fa)
      if (!sb.count(f)) add("fail", "extra_file", id, rel_run(f), rel_run(f) + ": not in the baseline");
    for (const auto& f : fb) {
      if (!sa.count(f)) continue;
      const std::string ra = rel_run(f), rb = rel_base(f);
      if (f == "timeseries.csv") compare_timeseries(ca, cb, ra, rb);
      else if (f == "model.json") compare_model(id, ra, rb);
      else if (f == "video.webm" || f == "video.mp4") compare_video(id, ra, rb);
      else compare_image(id, ra, read_png(run.root / ra), read_png(base.root / rb), -1);
    }
  }

  void summarize() {
    auto rank = [](const std::string& sev) { return sev == "fail" ? 3 : sev == "warn" ? 2 : sev == "info" ? 1 : 0; };
    std::vector<std::string> ids;
    std::set<std::string> seen;
    for (const auto& c : base.cases)
      if (seen.insert(c.id).second) ids.push_back(c.id);
    for (const auto& c : run.cases)
      if (seen.insert(c.id).second) ids.push_back(c.id);
    ids.push_back("");  // run-level items (cost, manifest)
    for (const auto& id : ids) {
      CaseReport cr;
      cr.case_id = id.empty() ? "(manifest)" : id;
      const Difference* worst = nullptr;
      for (const auto& d : result.differences) {
        if (d.case_id != id || d.severity == "info") continue;
        if (!worst || rank(d.severity) > rank(worst->severity) ||
            (rank(d.severity) == rank(worst->severity) && d.score > worst->score))
          worst = &d;
      }
      if (worst) {
        cr.status = worst->severity;
        cr.worst = worst->message.substr(prefix(id).size());
      } else {
        cr.status = "pass";
        const ColumnReport* wc = nullptr;
        int ncols = 0, nimages = 0;
        for (const auto& c : result.columns)
          if (c.case_id == id) {
            ++ncols;
            if (!wc || c.ratio > wc->ratio) wc = &c;
          }
        const ImageReport* wi = nullptr;
        for (const auto& im : result.images)
          if (im.case_id == id) {
            ++nimages;
            if (!wi || im.bad > wi->bad) wi = &im;
          }
        if (wc && wc->ratio > 0)
          cr.worst = "closest column " + wc->column + ": |a-b| " + shortnum(wc->abs_diff) + " at t=" + shortnum(wc->time) +
                     " (" + shortnum(wc->ratio) + " of allowed)";
        if (wi && wi->bad > 0)
          cr.worst += std::string(cr.worst.empty() ? "" : "; ") + "worst image " + wi->file +
                      (wi->frame >= 0 ? " frame " + std::to_string(wi->frame) : std::string()) + ": " +
                      std::to_string(wi->bad) + " bad pixels";
        if (cr.worst.empty() && (ncols || nimages))
          cr.worst = "identical (" + std::to_string(ncols) + " columns, " + std::to_string(nimages) + " images)";
        if (id.empty() && cr.worst.empty()) cr.worst = "counters and cost within ±" + pct(settings.counter_warn);
        if (cr.worst.empty()) cr.worst = "nothing to compare";
      }
      result.cases.push_back(std::move(cr));
    }
  }

  void run_all() {
    settings = opt.check_file ? load_settings(*opt.check_file) : Settings{};
    std::error_code ec;
    if (!fs::is_directory(opt.baseline_dir, ec))
      throw MissingInputError(opt.baseline_dir.string() + ": no such baseline folder (write one with talus check --update)");
    run = read_run_folder(opt.run_dir);
    base = read_run_folder(opt.baseline_dir);
    out_dir = opt.run_dir / "check";
    if (opt.write_outputs) {
      fs::remove_all(out_dir, ec);
      if (ec) throw IoError(out_dir.string() + ": cannot remove the previous check images (" + ec.message() + ")");
    }
    for (const auto& cb : base.cases) {
      const CaseEntry* ca = run.find(cb.id);
      if (!ca) add("fail", "missing_case", cb.id, cb.dir, "case missing in the run (" + cb.dir + ")");
      else compare_case(*ca, cb);
    }
    for (const auto& ca : run.cases)
      if (!base.find(ca.id)) add("fail", "extra_case", ca.id, ca.dir, "case not in the baseline (" + ca.dir + ")");
    compare_cost();
    compare_manifest_info();
    summarize();
    result.exit_code = result.fails() > 0 ? 1 : 0;
  }
};
}  // namespace

int Result::fails() const {
  return static_cast<int>(std::count_if(differences.begin(), differences.end(), [](const Difference& d) { return d.severity == "fail"; }));
}
int Result::warnings() const {
  return static_cast<int>(std::count_if(differences.begin(), differences.end(), [](const Difference& d) { return d.severity == "warn"; }));
}

Result run_check(const Options& options) {
  std::ostream& out = options.out ? *options.out : std::cout;
  std::ostream& err = options.err ? *options.err : std::cerr;
  Checker c{options, {}, {}, {}, {}, {}};
  try {
    c.run_all();
    if (options.write_outputs) write_reports(c.result, options);
    print_summary(c.result, options, out);
  } catch (const std::exception& e) {
    Result r;
    r.exit_code = 2;
    r.error = e.what();
    err << "talus check: error: " << e.what() << "\n";
    return r;
  }
  return std::move(c.result);
}

}  // namespace talus::check

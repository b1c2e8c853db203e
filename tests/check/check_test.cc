// Tests of `talus check` (issue 6): synthetic run folders built here (docs/LAYOUT.md), compared
// with copies that differ in one value, one block of pixels, one case, one column, one counter.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

#include <nlohmann/json.hpp>

#include "check/checker.h"
#include "check/image.h"
#include "io/io.h"
#include "video_writer.h"

namespace fs = std::filesystem;
using nlohmann::json;
namespace tc = talus::check;

namespace {

const std::vector<std::string> kColumns = {
    "t",  "x",  "y",  "z",      "vx",           "vy",           "vz",          "ax",
    "ay", "az", "energy", "latitude_deg", "longitude_deg", "constraint_norm", "kinetic", "potential",
    "stored", "damper_work", "energy_balance", "sigma_max_deg", "kappa_deg", "m_mr", "m_d", "euler_norm_dev"};
const std::vector<std::string> kCases = {"free-motion/classical", "free-motion/modified"};
constexpr int kRows = 11;  // t = 0, 0.01, ..., 0.1
constexpr int kW = 100, kH = 100;
constexpr double kSolverTol = 1e-10;  // rtol = atol in the synthetic manifests

// a smooth, case- and column-dependent value
double value(size_t col, double t, size_t case_index) {
  if (col == 0) return t;
  if (kColumns[col] == "constraint_norm" || kColumns[col] == "euler_norm_dev") return 1e-13 * (1 + t);
  return (0.05 + 0.1 * col) * std::sin(3.0 * t + 0.3 * col + static_cast<double>(case_index)) + 0.01 * col;
}

std::string fmt(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.12e", v);
  return b;
}

void write_table(const fs::path& path, const talus::io::Table& t) {
  std::string s;
  for (size_t j = 0; j < t.columns.size(); ++j) {
    if (j) s += ',';
    s += t.columns[j];
  }
  s += "\n";
  for (const auto& r : t.rows) {
    for (size_t j = 0; j < r.size(); ++j) {
      if (j) s += ',';
      s += fmt(r[j]);
    }
    s += "\n";
  }
  talus::io::write_file(path, s);
}

tc::Image test_image(int seed) {
  tc::Image im;
  im.width = kW;
  im.height = kH;
  im.pixels.resize(kW * kH * 4);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      uint8_t* p = &im.pixels[(y * kW + x) * 4];
      p[0] = static_cast<uint8_t>(40 + x + seed);
      p[1] = static_cast<uint8_t>(60 + y);
      p[2] = static_cast<uint8_t>(100 + ((x / 10 + y / 10) % 2) * 50);
      p[3] = 255;
    }
  return im;
}

json counters(int nfe) {
  return {{"nfe", nfe}, {"nfe_ls", 0}, {"nsteps", nfe / 2}, {"nje", 20}, {"netf", 4}, {"nni", nfe - 10}, {"nncf", 0}};
}

// a run folder following docs/LAYOUT.md
void make_run(const fs::path& dir, const std::vector<std::string>& cases = kCases) {
  json m = {{"program", {{"name", "talus"}, {"version", "0.1.0"}}},
            {"libraries", {{"sundials", "6.4.1"}}},
            {"experiment", {{"file", "experiments/synthetic.json"}, {"sha256", "00"}}},
            {"cases", json::array()},
            {"cost", json::array()}};
  for (size_t k = 0; k < cases.size(); ++k) {
    const std::string& id = cases[k];
    const std::string study = id.substr(0, id.find('/')), name = id.substr(id.find('/') + 1);
    m["cases"].push_back({{"study", study}, {"case", name}, {"dir", id}, {"status", "ok"}, {"horizon_s", 0.1},
                          {"report_step_s", 0.01},
                          {"solver", {{"rtol", kSolverTol}, {"atol", kSolverTol}, {"max_order", 5}}},
                          {"counters", counters(1000 + 100 * static_cast<int>(k))}, {"wall_s", 0.01 * (k + 1)}});
    m["cost"].push_back({{"study", study}, {"case", name}, {"horizon_s", 1}, {"counters", counters(2000)}, {"wall_s", 0.5}});
    talus::io::Table t;
    t.columns = kColumns;
    for (int i = 0; i < kRows; ++i) {
      std::vector<double> row;
      for (size_t j = 0; j < kColumns.size(); ++j) row.push_back(value(j, 0.01 * i, k));
      t.rows.push_back(row);
    }
    write_table(dir / id / "timeseries.csv", t);
    talus::io::write_file(dir / id / "model.json",
                          json({{"name", name}, {"gravity_m_s2", {0, 0, -9.81}}, {"observe", "main_foot"}}).dump(2));
    talus::io::write_file(dir / id / "frames" / "t0.050-front.png", tc::encode_png(test_image(static_cast<int>(k))));
  }
  talus::io::write_file(dir / "manifest.json", m.dump(2));
  talus::io::write_file(dir / "run.log", "not compared\n");
}

json read_json(const fs::path& p) { return json::parse(talus::io::read_file(p)); }
void write_json(const fs::path& p, const json& j) { talus::io::write_file(p, j.dump(2)); }

// changes one value of a CSV (row with t == time) by `delta`
void bump_csv(const fs::path& csv, const std::string& column, double time, double delta) {
  talus::io::Table t = talus::io::read_csv(csv);
  const int c = t.column(column), tc0 = t.column("t");
  for (auto& r : t.rows)
    if (std::fabs(r[tc0] - time) < 1e-12) r[c] += delta;
  write_table(csv, t);
}

double csv_value(const fs::path& csv, const std::string& column, double time) {
  talus::io::Table t = talus::io::read_csv(csv);
  for (auto& r : t.rows)
    if (std::fabs(r[t.column("t")] - time) < 1e-12) return r[t.column(column)];
  return NAN;
}

class Check : public ::testing::Test {
 protected:
  fs::path root, run, base;
  std::ostringstream out, err;
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    root = fs::temp_directory_path() / ("talus-check-" + std::to_string(::getpid()) + "-" + info->name());
    fs::remove_all(root);
    run = root / "run";
    base = root / "base";
    make_run(run);
    make_run(base);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(root);
    else std::fprintf(stderr, "kept %s\n-- out:\n%s\n-- err:\n%s\n", root.c_str(), out.str().c_str(), err.str().c_str());
  }
  tc::Result check(std::optional<fs::path> check_file = std::nullopt) {
    tc::Options o;
    o.run_dir = run;
    o.baseline_dir = base;
    o.check_file = check_file;
    o.out = &out;
    o.err = &err;
    return tc::run_check(o);
  }
  static std::vector<tc::Difference> of(const tc::Result& r, const std::string& kind) {
    std::vector<tc::Difference> v;
    for (const auto& d : r.differences)
      if (d.kind == kind) v.push_back(d);
    return v;
  }
  std::string csv(const std::string& id) const { return (run / id / "timeseries.csv").string(); }
};

// --- passes -------------------------------------------------------------------------------
TEST_F(Check, RunAgainstItsCopyPasses) {
  tc::Result r = check();
  EXPECT_EQ(r.exit_code, 0) << out.str();
  EXPECT_EQ(r.fails(), 0);
  EXPECT_EQ(r.warnings(), 0);
  EXPECT_EQ(r.columns.size(), 2 * (kColumns.size() - 1));  // every column but t, both cases
  EXPECT_EQ(r.images.size(), 2u);
  for (const auto& c : r.columns) EXPECT_EQ(c.compared, kRows) << c.column;
  const json j = read_json(run / "check.json");
  EXPECT_EQ(j["result"], "pass");
  EXPECT_EQ(j["exit_code"], 0);
  EXPECT_TRUE(fs::exists(run / "check.html"));
  EXPECT_NE(out.str().find("free-motion/classical"), std::string::npos);
}

TEST_F(Check, RunAgainstItselfPassesAndReportIsDeterministic) {
  base = run;
  ASSERT_EQ(check().exit_code, 0) << out.str();
  const std::string first = talus::io::read_file(run / "check.json");
  ASSERT_EQ(check().exit_code, 0);  // the report of the first check is not compared
  EXPECT_EQ(first, talus::io::read_file(run / "check.json"));
}

// --- one difference each ----------------------------------------------------------------------
TEST_F(Check, CsvValueChangedBy1e3Fails) {
  bump_csv(csv("free-motion/modified"), "y", 0.05, 1e-3);
  tc::Result r = check();
  EXPECT_EQ(r.exit_code, 1);
  auto v = of(r, "value");
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].case_id, "free-motion/modified");
  EXPECT_EQ(v[0].file, "free-motion/modified/timeseries.csv");
  EXPECT_EQ(v[0].column, "y");
  ASSERT_TRUE(v[0].time);
  EXPECT_NEAR(*v[0].time, 0.05, 1e-15);
  EXPECT_NEAR(*v[0].abs_diff, 1e-3, 1e-12);
  for (const char* s : {"free-motion/modified", "free-motion/modified/timeseries.csv", "column y", "t=0.05"})
    EXPECT_NE(v[0].message.find(s), std::string::npos) << s << " not in: " << v[0].message;
  EXPECT_NE(out.str().find(v[0].message), std::string::npos);  // printed in the terminal summary
  const json j = read_json(run / "check.json");
  EXPECT_EQ(j["result"], "fail");
  bool found = false;
  for (const auto& d : j["differences"])
    if (d["kind"] == "value")
      found = d["case"] == "free-motion/modified" && d["file"] == "free-motion/modified/timeseries.csv" &&
              d["column"] == "y" && std::fabs(d["time"].get<double>() - 0.05) < 1e-15;
  EXPECT_TRUE(found) << j.dump(1);
  // the other case and the other columns still pass
  for (const auto& c : r.columns) EXPECT_EQ(c.pass, c.case_id != "free-motion/modified" || c.column != "y");
}

TEST_F(Check, ImageWithChangedBlockFailsAndWritesTriplet) {
  tc::Image im = tc::read_png(run / "free-motion/classical/frames/t0.050-front.png");
  for (int y = 30; y < 50; ++y)
    for (int x = 10; x < 30; ++x) im.pixels[(y * kW + x) * 4 + 1] ^= 0x80;
  talus::io::write_file(run / "free-motion/classical/frames/t0.050-front.png", tc::encode_png(im));
  tc::Result r = check();
  EXPECT_EQ(r.exit_code, 1);
  auto v = of(r, "image");
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].case_id, "free-motion/classical");
  EXPECT_EQ(v[0].file, "free-motion/classical/frames/t0.050-front.png");
  EXPECT_EQ(*v[0].bad_pixels, 400);
  EXPECT_EQ(*v[0].total_pixels, kW * kH);
  EXPECT_NE(v[0].message.find("400 of 10000 pixels"), std::string::npos) << v[0].message;
  // actual, expected and diff images, decoded back
  const fs::path stem = run / "check/free-motion/classical/frames/t0.050-front";
  tc::Image actual = tc::read_png(stem.string() + "-actual.png");
  tc::Image expected = tc::read_png(stem.string() + "-expected.png");
  tc::Image diff = tc::read_png(stem.string() + "-diff.png");
  EXPECT_EQ(actual.pixels, im.pixels);
  EXPECT_EQ(expected.pixels, tc::read_png(base / "free-motion/classical/frames/t0.050-front.png").pixels);
  auto px = [&](int x, int y) { return &diff.pixels[(y * kW + x) * 4]; };
  EXPECT_EQ(px(15, 35)[0], 255);
  EXPECT_EQ(px(15, 35)[1], 0);  // red inside the block
  EXPECT_EQ(px(80, 80)[0], px(80, 80)[1]);  // grey outside
  const json j = read_json(run / "check.json");
  bool listed = false;
  for (const auto& d : j["differences"])
    if (d["kind"] == "image")
      listed = d["case"] == "free-motion/classical" && d["file"] == "free-motion/classical/frames/t0.050-front.png" &&
               d["bad_pixels"] == 400 && d["total_pixels"] == kW * kH;
  EXPECT_TRUE(listed) << j.dump(1);
  const std::string html = talus::io::read_file(run / "check.html");
  EXPECT_NE(html.find("<img src=\"check/free-motion/classical/frames/t0.050-front-diff.png\""), std::string::npos);
}

TEST_F(Check, MissingCaseFails) {
  json m = read_json(run / "manifest.json");
  m["cases"].erase(1);
  write_json(run / "manifest.json", m);
  fs::remove_all(run / "free-motion/modified");
  tc::Result r = check();
  EXPECT_EQ(r.exit_code, 1);
  auto v = of(r, "missing_case");
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].case_id, "free-motion/modified");
  EXPECT_NE(out.str().find("free-motion/modified: case missing in the run"), std::string::npos) << out.str();
}

TEST_F(Check, ExtraCaseFails) {
  make_run(run, {"free-motion/classical", "free-motion/modified", "link-length/l0.0360"});
  tc::Result r = check();
  EXPECT_EQ(r.exit_code, 1);
  auto v = of(r, "extra_case");
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].case_id, "link-length/l0.0360");
}

TEST_F(Check, RemovedColumnFails) {
  talus::io::Table t = talus::io::read_csv(csv("free-motion/classical"));
  const int c = t.column("vz");
  t.columns.erase(t.columns.begin() + c);
  for (auto& row : t.rows) row.erase(row.begin() + c);
  write_table(csv("free-motion/classical"), t);
  tc::Result r = check();
  EXPECT_EQ(r.exit_code, 1);
  auto v = of(r, "missing_column");
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].column, "vz");
  EXPECT_EQ(v[0].file, "free-motion/classical/timeseries.csv");
  EXPECT_NE(v[0].message.find("free-motion/classical/timeseries.csv: column vz missing"), std::string::npos) << v[0].message;
  EXPECT_EQ(r.columns.size(), 2 * (kColumns.size() - 1) - 1);
}

TEST_F(Check, ExtraColumnAndMissingFrameAndMissingInstantFail) {
  talus::io::Table t = talus::io::read_csv(csv("free-motion/classical"));
  t.columns.push_back("new_col");
  for (auto& row : t.rows) row.push_back(1.0);
  t.rows.pop_back();  // t = 0.1 only in the baseline
  write_table(csv("free-motion/classical"), t);
  fs::remove(run / "free-motion/modified/frames/t0.050-front.png");
  tc::Result r = check();
  EXPECT_EQ(r.exit_code, 1);
  ASSERT_EQ(of(r, "extra_column").size(), 1u);
  EXPECT_EQ(of(r, "extra_column")[0].column, "new_col");
  auto inst = of(r, "instants");
  ASSERT_EQ(inst.size(), 1u);
  EXPECT_NEAR(*inst[0].time, 0.1, 1e-15);
  EXPECT_NE(inst[0].message.find("1 only in the baseline (first t=0.1)"), std::string::npos) << inst[0].message;
  auto mf = of(r, "missing_file");
  ASSERT_EQ(mf.size(), 1u);
  EXPECT_EQ(mf[0].file, "free-motion/modified/frames/t0.050-front.png");
}

TEST_F(Check, ModelChangeFails) {
  json m = read_json(run / "free-motion/classical/model.json");
  m["gravity_m_s2"][2] = -9.8;
  write_json(run / "free-motion/classical/model.json", m);
  tc::Result r = check();
  EXPECT_EQ(r.exit_code, 1);
  auto v = of(r, "model");
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].column, "/gravity_m_s2/2");
}

// --- tolerance edges ---------------------------------------------------------------------------
TEST_F(Check, DefaultTolerancesFollowTheSolver) {
  tc::Settings s;
  tc::Tolerance x = tc::tolerance_for(s, "x", 1e-10, 1e-10);
  EXPECT_DOUBLE_EQ(x.rtol, 1e-8);
  EXPECT_DOUBLE_EQ(x.atol, 1e-8);
  EXPECT_EQ(x.cls, "positions");
  tc::Tolerance cn = tc::tolerance_for(s, "constraint_norm", 1e-14, 1e-14);
  EXPECT_EQ(cn.rtol, 0.0);
  EXPECT_DOUBLE_EQ(cn.atol, 1e-9);  // the floor of the diagnostics
  EXPECT_EQ(tc::column_class("latitude_deg"), "angles");
  EXPECT_EQ(tc::column_class("ankle_damper.work_J"), "energy");
  EXPECT_EQ(tc::column_class("ankle_rom.moment_N_m"), "moments");
  EXPECT_EQ(tc::column_class("vy"), "velocities");
  EXPECT_EQ(tc::column_class("az"), "accelerations");
}

TEST_F(Check, NumericJustInsidePassesJustOutsideFails) {
  const std::string file = csv("free-motion/classical");
  const double b = csv_value(file, "x", 0.03);
  const double allowed = 100 * kSolverTol + 100 * kSolverTol * std::fabs(b);
  bump_csv(file, "x", 0.03, 0.9 * allowed);
  EXPECT_EQ(check().exit_code, 0) << out.str();
  bump_csv(file, "x", 0.03, 0.2 * allowed);  // now 1.1 x allowed
  tc::Result r = check();
  EXPECT_EQ(r.exit_code, 1);
  ASSERT_EQ(of(r, "value").size(), 1u);
  EXPECT_NEAR(*of(r, "value")[0].abs_diff / *of(r, "value")[0].allowed, 1.1, 1e-3);
}

TEST_F(Check, CheckFileWidensAColumnClass) {
  bump_csv(csv("free-motion/classical"), "vy", 0.05, 1e-3);
  EXPECT_EQ(check().exit_code, 1);
  talus::io::write_file(root / "tol.json", R"({"timeseries": {"classes": {"velocities": {"atol": 2e-3}}}})");
  EXPECT_EQ(check(root / "tol.json").exit_code, 0) << out.str();
  talus::io::write_file(root / "col.json", R"({"timeseries": {"columns": {"vy": {"atol": 5e-4, "rtol": 0}}}})");
  EXPECT_EQ(check(root / "col.json").exit_code, 1);
}

TEST_F(Check, CheckFileUnknownKeyIsRejectedWithItsPath) {
  talus::io::write_file(root / "bad.json", "{\n  \"timeseries\": {\"clases\": {}}\n}\n");
  tc::Result r = check(root / "bad.json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.error.find("bad.json:2:"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("/timeseries/clases"), std::string::npos) << r.error;
  EXPECT_NE(err.str().find("unknown key \"clases\""), std::string::npos) << err.str();
  EXPECT_THROW(tc::parse_settings(json::parse(R"({"images": {"channel_tolerance": 300}})"), "x.json"), talus::ConfigError);
  EXPECT_THROW(tc::parse_settings(json::parse(R"({"counters": {"warn": 0.5, "fail": 0.2}})"), "x.json"), talus::ConfigError);
  EXPECT_THROW(tc::parse_settings(json::parse(R"({"timeseries": {"classes": {"positions": {"rtl": 1}}}})"), "x.json"),
               talus::ConfigError);
}

void change_pixels(const fs::path& png, int count, int delta) {
  tc::Image im = tc::read_png(png);
  for (int p = 0; p < count; ++p) im.pixels[p * 4 + 2] = static_cast<uint8_t>(im.pixels[p * 4 + 2] + delta);
  talus::io::write_file(png, tc::encode_png(im));
}

TEST_F(Check, PixelFractionEdge) {
  const fs::path png = run / "free-motion/modified/frames/t0.050-front.png";
  change_pixels(png, 50, 40);  // 50 of 10000 = 0.5 %: not above the limit
  tc::Result r = check();
  EXPECT_EQ(r.exit_code, 0) << out.str();
  ASSERT_EQ(r.images.size(), 2u);
  EXPECT_EQ(r.images[1].bad, 50);
  make_run(run);
  change_pixels(png, 51, 40);  // 0.51 %
  r = check();
  EXPECT_EQ(r.exit_code, 1);
  ASSERT_EQ(of(r, "image").size(), 1u);
  EXPECT_EQ(*of(r, "image")[0].bad_pixels, 51);
}

TEST_F(Check, ChannelToleranceEdge) {
  const fs::path png = run / "free-motion/modified/frames/t0.050-front.png";
  change_pixels(png, kW * kH, 4);  // every pixel, blue + 4/255: within tolerance
  tc::Result r = check();
  EXPECT_EQ(r.exit_code, 0) << out.str();
  EXPECT_EQ(r.images[1].bad, 0);
  EXPECT_EQ(r.images[1].max_channel_diff, 4);
  make_run(run);
  change_pixels(png, kW * kH, 5);
  r = check();
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(*of(r, "image")[0].bad_pixels, kW * kH);
  // a check file can allow it
  talus::io::write_file(root / "img.json", R"({"images": {"channel_tolerance": 5}})");
  EXPECT_EQ(check(root / "img.json").exit_code, 0);
}

TEST_F(Check, ImageSizeChangeFails) {
  tc::Image im = test_image(0);
  im.width = 50;
  im.pixels.resize(50 * kH * 4);
  talus::io::write_file(run / "free-motion/classical/frames/t0.050-front.png", tc::encode_png(im));
  tc::Result r = check();
  EXPECT_EQ(r.exit_code, 1);
  ASSERT_EQ(of(r, "image_size").size(), 1u);
  EXPECT_NE(of(r, "image_size")[0].message.find("size 50x100, baseline 100x100"), std::string::npos);
}

// --- counters ------------------------------------------------------------------------------------
void scale_nfe(const fs::path& manifest, double factor) {
  json m = read_json(manifest);
  m["cases"][0]["counters"]["nfe"] = static_cast<int>(std::lround(1000 * factor));
  write_json(manifest, m);
}

TEST_F(Check, CounterPlus15PercentWarns) {
  scale_nfe(run / "manifest.json", 1.15);
  tc::Result r = check();
  EXPECT_EQ(r.exit_code, 0) << out.str();
  EXPECT_EQ(r.warnings(), 1);
  auto v = of(r, "counter");
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].severity, "warn");
  EXPECT_EQ(v[0].column, "nfe");
  EXPECT_NE(v[0].message.find("+15.0%"), std::string::npos) << v[0].message;
  EXPECT_EQ(r.cases[0].status, "warn");
}

TEST_F(Check, CounterPlus30PercentFails) {
  scale_nfe(run / "manifest.json", 1.30);
  tc::Result r = check();
  EXPECT_EQ(r.exit_code, 1);
  auto v = of(r, "counter");
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].severity, "fail");
  EXPECT_EQ(v[0].case_id, "free-motion/classical");
}

TEST_F(Check, CostEntryAndWallTime) {
  json m = read_json(run / "manifest.json");
  m["cost"][1]["counters"]["nsteps"] = 2000;  // baseline 1000: +100 %
  m["cases"][0]["wall_s"] = 1000.0;            // never compared
  m["cost"][0]["wall_s"] = 99.0;
  write_json(run / "manifest.json", m);
  tc::Result r = check();
  EXPECT_EQ(r.exit_code, 1);
  auto v = of(r, "cost");
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].column, "nsteps");
  EXPECT_NE(v[0].message.find("free-motion/modified horizon 1 s"), std::string::npos) << v[0].message;
}

// --- unreadable input --------------------------------------------------------------------------
TEST_F(Check, MissingBaselineExits2) {
  base = root / "nowhere";
  tc::Result r = check();
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(err.str().find("nowhere"), std::string::npos) << err.str();
}

TEST_F(Check, CorruptBaselineManifestExits2NamingTheFile) {
  talus::io::write_file(base / "manifest.json", "{\"cases\": [\n");
  tc::Result r = check();
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.error.find((base / "manifest.json").string()), std::string::npos) << r.error;
}

TEST_F(Check, MalformedBaselineCsvExits2NamingFileAndLine) {
  std::string s = talus::io::read_file(base / "free-motion/classical/timeseries.csv");
  s.replace(s.find('\n', s.find('\n') + 1) + 1, 1, "x");  // line 3 starts with garbage
  talus::io::write_file(base / "free-motion/classical/timeseries.csv", s);
  tc::Result r = check();
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.error.find("timeseries.csv:3"), std::string::npos) << r.error;
}

TEST_F(Check, CorruptBaselinePngExits2) {
  talus::io::write_file(base / "free-motion/classical/frames/t0.050-front.png", "not a png");
  tc::Result r = check();
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.error.find("t0.050-front.png"), std::string::npos) << r.error;
}

// --- video ---------------------------------------------------------------------------------------
std::vector<tc::Image> moving_frames(int n, bool with_block) {
  std::vector<tc::Image> v;
  for (int i = 0; i < n; ++i) {
    tc::Image im = test_image(3 * i);
    if (with_block && i >= n / 2)
      for (int y = 20; y < 60; ++y)
        for (int x = 20; x < 60; ++x) {
          uint8_t* p = &im.pixels[(y * kW + x) * 4];
          p[0] = 250, p[1] = 250, p[2] = 20;
        }
    v.push_back(im);
  }
  return v;
}

TEST(CheckVideo, SampleIndices) {
  EXPECT_EQ(tc::sample_indices(100, 5), (std::vector<int>{0, 25, 50, 74, 99}));
  EXPECT_EQ(tc::sample_indices(3, 5), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(tc::sample_indices(0, 5), std::vector<int>{});
}

TEST_F(Check, VideoFramesAreDecodedAndCompared) {
  for (const fs::path& d : {run, base}) tc::testing::write_mp4(d / "free-motion/classical/video.mp4", moving_frames(20, false));
  EXPECT_EQ(tc::count_video_frames(run / "free-motion/classical/video.mp4"), 20);
  tc::Result r = check();
  EXPECT_EQ(r.exit_code, 0) << out.str();
  int frames = 0;
  for (const auto& im : r.images) frames += im.frame >= 0;
  EXPECT_EQ(frames, 5);
  // decoded pixels resemble the encoded ones (lossy, high quality)
  auto decoded = tc::decode_video_frames(run / "free-motion/classical/video.mp4", {0});
  ASSERT_EQ(decoded.size(), 1u);
  tc::PixelStats s = tc::compare_pixels(decoded[0], moving_frames(1, false)[0], 24);
  EXPECT_LT(s.bad_fraction(), 0.05);

  tc::testing::write_mp4(run / "free-motion/classical/video.mp4", moving_frames(20, true));
  r = check();
  EXPECT_EQ(r.exit_code, 1);
  auto v = of(r, "image");
  ASSERT_GE(v.size(), 2u);  // frames 10..19 changed; sampled 14 and 19
  for (const auto& d : v) {
    EXPECT_GE(*d.frame, 10);
    EXPECT_EQ(d.file, "free-motion/classical/video.mp4");
    EXPECT_GT(*d.bad_pixels, 1000);
  }
  EXPECT_TRUE(fs::exists(run / "check/free-motion/classical/video.mp4-f00019-diff.png"));

  tc::testing::write_mp4(run / "free-motion/classical/video.mp4", moving_frames(15, false));
  r = check();
  EXPECT_EQ(r.exit_code, 1);
  ASSERT_EQ(of(r, "video_frames").size(), 1u);
  EXPECT_NE(of(r, "video_frames")[0].message.find("15 frames, baseline 20"), std::string::npos);
}

TEST_F(Check, CorruptVideoExits2NamingTheFile) {
  tc::testing::write_mp4(base / "free-motion/classical/video.mp4", moving_frames(4, false));
  talus::io::write_file(run / "free-motion/classical/video.mp4", "not a video at all");
  tc::Result r = check();
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.error.find((run / "free-motion/classical/video.mp4").string()), std::string::npos) << r.error;
}

TEST_F(Check, MissingVideoFails) {
  tc::testing::write_mp4(base / "free-motion/modified/video.mp4", moving_frames(4, false));
  tc::Result r = check();
  EXPECT_EQ(r.exit_code, 1);
  ASSERT_EQ(of(r, "missing_file").size(), 1u);
  EXPECT_EQ(of(r, "missing_file")[0].file, "free-motion/modified/video.mp4");
}

// --- update ------------------------------------------------------------------------------------
TEST_F(Check, UpdateWritesTheBaselineAndListsChanges) {
  const fs::path nb = root / "baselines" / "new";
  tc::Options o;
  o.run_dir = run;
  o.baseline_dir = nb;
  o.out = &out;
  o.err = &err;
  tc::UpdateResult u = tc::update_baseline(o);
  ASSERT_EQ(u.exit_code, 0) << err.str();
  EXPECT_EQ(u.added.size(), 1u + 2 * 3);  // manifest + per case timeseries, model, frame
  EXPECT_FALSE(fs::exists(nb / "run.log"));
  EXPECT_TRUE(fs::exists(nb / "free-motion/modified/frames/t0.050-front.png"));
  base = nb;
  EXPECT_EQ(check().exit_code, 0) << out.str();

  // refresh after changes: one value changed, one frame removed, a video added
  bump_csv(csv("free-motion/classical"), "z", 0.02, 1e-3);
  fs::remove(run / "free-motion/modified/frames/t0.050-front.png");
  tc::testing::write_mp4(run / "free-motion/modified/video.mp4", moving_frames(3, false));
  EXPECT_EQ(check().exit_code, 1);
  std::ostringstream listing;
  o.out = &listing;
  u = tc::update_baseline(o);
  ASSERT_EQ(u.exit_code, 0) << err.str();
  EXPECT_EQ(u.added, std::vector<std::string>{"free-motion/modified/video.mp4"});
  EXPECT_EQ(u.removed, std::vector<std::string>{"free-motion/modified/frames/t0.050-front.png"});
  EXPECT_NE(std::find(u.changed.begin(), u.changed.end(), "free-motion/classical/timeseries.csv"), u.changed.end());
  EXPECT_NE(listing.str().find("removed  free-motion/modified/frames/t0.050-front.png"), std::string::npos) << listing.str();
  EXPECT_EQ(check().exit_code, 0) << out.str();
}

TEST_F(Check, FailedUpdateLeavesTheOldBaseline) {
  const std::string before = talus::io::read_file(base / "free-motion/classical/timeseries.csv");
  fs::remove(run / "manifest.json");
  tc::Options o;
  o.run_dir = run;
  o.baseline_dir = base;
  o.out = &out;
  o.err = &err;
  EXPECT_EQ(tc::update_baseline(o).exit_code, 2);
  EXPECT_EQ(talus::io::read_file(base / "free-motion/classical/timeseries.csv"), before);
  // a case file that cannot be read half way through the copy
  make_run(run);
  fs::remove(run / "free-motion/modified/model.json");
  fs::create_directories(run / "free-motion/modified/model.json");  // unreadable as a file, even for root
  EXPECT_EQ(tc::update_baseline(o).exit_code, 2);
  EXPECT_NE(err.str().find("model.json"), std::string::npos) << err.str();
  EXPECT_EQ(talus::io::read_file(base / "free-motion/classical/timeseries.csv"), before);
  EXPECT_TRUE(fs::is_regular_file(base / "free-motion/modified/model.json"));
  for (const auto& e : fs::directory_iterator(root))  // no staging folder left behind
    EXPECT_EQ(e.path().filename().string().find(".base.staging"), std::string::npos) << e.path();
}

// --- the real binary ---------------------------------------------------------------------------------
int run_binary(const std::string& args) {
  int st = std::system((std::string(TALUS_BINARY) + " " + args + " >/dev/null 2>&1").c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

TEST_F(Check, TalusBinaryExitCodes) {
  if (!fs::exists(TALUS_BINARY)) GTEST_SKIP() << TALUS_BINARY << " not built (the whole program does not link yet?)";
  EXPECT_EQ(run_binary("check " + run.string() + " --baseline " + base.string()), 0);
  bump_csv(csv("free-motion/classical"), "x", 0.05, 1e-3);
  EXPECT_EQ(run_binary("check " + run.string() + " --baseline " + base.string()), 1);
  EXPECT_EQ(run_binary("check " + run.string()), 2);  // no --baseline
  EXPECT_EQ(run_binary("check " + run.string() + " --baseline " + base.string() + " --bogus"), 2);
  EXPECT_EQ(run_binary("check " + run.string() + " --baseline " + (root / "none").string()), 2);
  EXPECT_EQ(run_binary("check --update " + run.string() + " --baseline " + (root / "b2").string()), 0);
  EXPECT_EQ(run_binary("check " + run.string() + " --baseline " + (root / "b2").string()), 0);
}

}  // namespace

// The sensitivity section's statistics: Wilson intervals against published values, Spearman's rank
// correlation with ties against a hand computation, and a sweep whose claim holds by construction
// in k of n samples reports k/n with the right interval, in the table and in the report.
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "io/io.h"
#include "io/run_folder.h"
#include "reports/sensitivity.h"
#include "shell.h"

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
namespace rf = talus::io::run_folder;
namespace sens = talus::reports::sensitivity;

TEST(Sensitivity, WilsonIntervalsMatchPublishedValues) {
  // Newcombe (1998), Stat. Med. 17: 857, Table I: 95 % score interval of 81/263 is 0.2553-0.3662,
  // of 0/10 is 0-0.2775
  auto a = sens::wilson(81, 263);
  EXPECT_NEAR(a.lo, 0.2553, 5e-5);
  EXPECT_NEAR(a.hi, 0.3662, 5e-5);
  auto b = sens::wilson(0, 10);
  EXPECT_EQ(b.lo, 0.0);
  EXPECT_NEAR(b.hi, 0.2775, 5e-5);
  auto c = sens::wilson(10, 10);
  EXPECT_NEAR(c.lo, 1 - 0.2775, 5e-5);
  EXPECT_NEAR(c.hi, 1.0, 1e-15);
}

TEST(Sensitivity, SpearmanRanksTiesAtTheirAverage) {
  // ranks of y: 1, 2, 3.5, 5, 3.5; Pearson of the ranks: 8 / sqrt(10 * 9.5)
  EXPECT_NEAR(sens::spearman({1, 2, 3, 4, 5}, {5, 6, 7, 8, 7}), 8.0 / std::sqrt(95.0), 1e-15);
  EXPECT_DOUBLE_EQ(sens::spearman({1, 2, 3, 4}, {1, 8, 27, 64}), 1.0);  // monotone, not linear
  EXPECT_DOUBLE_EQ(sens::spearman({1, 2, 3, 4}, {4, 3, 2, 1}), -1.0);
  EXPECT_TRUE(std::isnan(sens::spearman({1, 2, 3}, {2, 2, 2})));
}

TEST(Sensitivity, AClaimHoldingByConstructionInKOfNReportsKOverN) {
  const fs::path dir = fs::temp_directory_path() / ("talus-sens-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  // gravity up in 3 of 10 samples: the pendulum, released level (z = 0), rises above z = 0 only then
  const json ex = {
      {"name", "k-of-n"}, {"model", TALUS_TEST_SOURCE_DIR "/experiments/examples/models/double_pendulum.json"},
      {"defaults", {{"horizon_s", 0.2}, {"report_step_s", 0.01}}},
      {"studies", json::array({{{"id", "g"},
                                {"sweep", {{"design", "grid"}, {"keep_series", "none"},
                                           {"parameters", json::array({{{"name", "gz"}, {"path", "gravity_m_s2/2"},
                                                                        {"values", {-9.81, 9.81, -5.0, -2.0, 4.0, -1.0, -7.0, 2.0, -3.0, -8.0}}}})},
                                           {"metrics", {{"z_end_m", {{"metric", "value_at"}, {"column", "z"}, {"from_end_s", 0}}}}},
                                           {"claims", json::array({{{"id", "rises"}, {"statement", "the pendulum rises"},
                                                                    {"numbers", {{"z", {{"metric", "max"}, {"column", "z"}}}}},
                                                                    {"test", {{"test", ">"}, {"a", "z"}, {"b", 1e-3}}}}})}}}}})}};
  std::ofstream(dir / "exp.json") << ex.dump(1);
  const auto o = talus::test::shell(std::string(TALUS_BINARY) + " run " + (dir / "exp.json").string() +
                                    " --no-render --no-cost --no-progress --out " + (dir / "out").string());
  ASSERT_EQ(o.rc, 0) << o.output;
  const json manifest = json::parse(std::ifstream(dir / "out" / rf::kManifest));
  const auto cols = rf::sweep_columns(manifest);
  ASSERT_EQ(cols.size(), 1u);
  const auto rates = sens::hold_rates(rf::read_sweep(dir / "out", cols[0]));
  ASSERT_EQ(rates.size(), 1u);
  EXPECT_EQ(rates[0].holds, 3);
  EXPECT_EQ(rates[0].judged, 10);
  EXPECT_DOUBLE_EQ(rates[0].rate, 0.3);
  // Newcombe (1998) Table I does not list 3/10; the score interval written out: 0.1078-0.6032
  EXPECT_NEAR(rates[0].ci.lo, 0.10779126740630099, 1e-12);
  EXPECT_NEAR(rates[0].ci.hi, 0.6032218525388546, 1e-12);
  const std::string html = talus::io::read_file(dir / "out" / "index.html");
  EXPECT_NE(html.find("claim rises holds in 3 of 10 samples, 30 % [11, 60]"), std::string::npos);
  for (const char* f : {"sweep-g-scatter.svg", "sweep-g-distributions.svg", "sweep-g-hold-rates.svg", "sweep-g-hold-rates.csv"})
    EXPECT_TRUE(fs::exists(dir / "out" / "figures" / f)) << f;
  // the scatter's Spearman: the final height grows with gz
  const std::string svg = talus::io::read_file(dir / "out" / "figures" / "sweep-g-scatter.svg");
  EXPECT_NE(svg.find("z_end_m vs gz: ρs 1.00"), std::string::npos) << svg.substr(0, 3000);
  fs::remove_all(dir);
}

TEST(Sensitivity, OneAtATimeGivesVariedColumnAndATornado) {
  const fs::path dir = fs::temp_directory_path() / ("talus-oat-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  // the final height moves much more with gravity than with the outer rod's mass (a pendulum's
  // motion does not depend on a uniform scale of its masses, only on their ratio)
  const json ex = {
      {"name", "oat"}, {"model", TALUS_TEST_SOURCE_DIR "/experiments/examples/models/double_pendulum.json"},
      {"defaults", {{"horizon_s", 0.2}, {"report_step_s", 0.01}}},
      {"studies", json::array({{{"id", "o"},
                                {"sweep", {{"design", "one_at_a_time"}, {"keep_series", "none"},
                                           {"parameters", json::array({{{"name", "gz"}, {"path", "gravity_m_s2/2"}, {"values", {-12.0, -6.0}}},
                                                                       {{"name", "m2"}, {"path", "bodies/rod2/mass_kg"}, {"values", {0.45, 0.55}}}})},
                                           {"metrics", {{"z_end_m", {{"metric", "value_at"}, {"column", "z"}, {"from_end_s", 0}}}}}}}}})}};
  std::ofstream(dir / "exp.json") << ex.dump(1);
  const auto o = talus::test::shell(std::string(TALUS_BINARY) + " run " + (dir / "exp.json").string() +
                                    " --no-render --no-cost --no-progress --out " + (dir / "out").string());
  ASSERT_EQ(o.rc, 0) << o.output;
  const auto t = talus::io::parse_text_csv(talus::io::read_file(dir / "out" / "o" / rf::kSweep), "sweep.csv");
  ASSERT_EQ(t.rows.size(), 5u);
  const int v = t.column("varied"), g = t.column("gz"), m = t.column("m2");
  ASSERT_GE(v, 0);
  // base (the model's -9.81 and 0.5), then gz's two values, then m2's
  const std::vector<std::vector<std::string>> want = {{"", "-9.81", "0.5"}, {"gz", "-12.0", "0.5"}, {"gz", "-6.0", "0.5"},
                                                      {"m2", "-9.81", "0.45"}, {"m2", "-9.81", "0.55"}};
  for (size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(t.rows[i][static_cast<size_t>(v)], want[i][0]);
    EXPECT_EQ(std::stod(t.rows[i][static_cast<size_t>(g)]), std::stod(want[i][1]));
    EXPECT_EQ(std::stod(t.rows[i][static_cast<size_t>(m)]), std::stod(want[i][2]));
  }
  const std::string html = talus::io::read_file(dir / "out" / "index.html");
  EXPECT_TRUE(fs::exists(dir / "out" / "figures" / "sweep-o-tornado.svg"));
  EXPECT_NE(html.find("z_end_m: 1 gz ("), std::string::npos) << "gravity ranks first";
  fs::remove_all(dir);
}

// a log-uniform parameter is scattered on a logarithmic axis: decade ticks (10^k labels), each
// point at x0 + (log10 v - k_lo)/(k_hi - k_lo) w between the first and last decade's ticks, and a
// uniform one on a linear axis in the same figure
TEST(Sensitivity, ALogUniformParameterIsScatteredOnALogarithmicAxis) {
  const fs::path dir = fs::temp_directory_path() / ("talus-logx-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const json ex = {
      {"name", "logx"}, {"model", TALUS_TEST_SOURCE_DIR "/experiments/examples/models/double_pendulum.json"},
      {"defaults", {{"horizon_s", 0.1}, {"report_step_s", 0.01}}},
      {"studies", json::array({{{"id", "l"},
                                {"sweep", {{"design", "random"}, {"samples", 12}, {"seed", 3}, {"keep_series", "none"},
                                           {"parameters", json::array({{{"name", "m2"}, {"path", "bodies/rod2/mass_kg"},
                                                                        {"distribution", {{"type", "log_uniform"}, {"min", 0.01}, {"max", 10.0}}}},
                                                                       {{"name", "gz"}, {"path", "gravity_m_s2/2"},
                                                                        {"distribution", {{"type", "uniform"}, {"min", -12.0}, {"max", -6.0}}}}})},
                                           {"metrics", {{"z_end_m", {{"metric", "value_at"}, {"column", "z"}, {"from_end_s", 0}}}}}}}}})}};
  std::ofstream(dir / "exp.json") << ex.dump(1);
  const auto o = talus::test::shell(std::string(TALUS_BINARY) + " run " + (dir / "exp.json").string() +
                                    " --no-render --no-cost --no-progress --out " + (dir / "out").string());
  ASSERT_EQ(o.rc, 0) << o.output;
  const std::string svg = talus::io::read_file(dir / "out" / "figures" / "sweep-l-scatter.svg");
  const auto t = talus::io::parse_text_csv(talus::io::read_file(dir / "out" / "l" / rf::kSweep), "sweep.csv");
  const int m2 = t.column("m2");
  ASSERT_GE(m2, 0);
  double lo = INFINITY, hi = 0;
  for (const auto& r : t.rows) {
    lo = std::min(lo, std::stod(r[static_cast<size_t>(m2)]));
    hi = std::max(hi, std::stod(r[static_cast<size_t>(m2)]));
  }
  const int k_lo = static_cast<int>(std::floor(std::log10(lo))), k_hi = static_cast<int>(std::ceil(std::log10(hi)));
  ASSERT_GE(k_hi - k_lo, 2) << "the samples span decades";
  // the first panel's (m2's) x ticks: a label 10^k at each decade from k_lo to k_hi, evenly spaced
  std::vector<double> tick_x;
  std::vector<std::string> tick_label;
  for (size_t at = svg.find("<text class=\"tick-label\""); at != std::string::npos; at = svg.find("<text class=\"tick-label\"", at + 1)) {
    const std::string el = svg.substr(at, svg.find("</text>", at) - at);
    if (el.find("text-anchor=\"middle\"") == std::string::npos) break;
    const size_t xq = el.find(" x=\"") + 4;
    tick_x.push_back(std::stod(el.substr(xq, el.find('"', xq) - xq)));
    tick_label.push_back(el.substr(el.find('>') + 1));
  }
  ASSERT_EQ(tick_x.size(), static_cast<size_t>(k_hi - k_lo + 1));
  for (int k = k_lo; k <= k_hi; ++k) {
    const std::string e = k < 0 ? "\u2212" + std::to_string(-k) : std::to_string(k);
    EXPECT_EQ(tick_label[static_cast<size_t>(k - k_lo)], "10<tspan dy=\"-5\" font-size=\"0.8em\">" + e + "</tspan>");
  }
  for (size_t k = 2; k < tick_x.size(); ++k) EXPECT_NEAR(tick_x[k] - tick_x[k - 1], tick_x[1] - tick_x[0], 0.11) << "decades evenly spaced";
  // each case's marker in the first panel (the first markers of the file) where log10 m2 puts it
  std::vector<double> cx;
  for (size_t at = svg.find("<circle class=\"marker\""); at != std::string::npos && cx.size() < t.rows.size();
       at = svg.find("<circle class=\"marker\"", at + 1)) {
    const size_t q = svg.find(" cx=\"", at) + 5;
    cx.push_back(std::stod(svg.substr(q, svg.find('"', q) - q)));
  }
  ASSERT_EQ(cx.size(), t.rows.size());
  for (size_t i = 0; i < t.rows.size(); ++i) {
    const double v = std::stod(t.rows[i][static_cast<size_t>(m2)]);
    EXPECT_NEAR(cx[i], tick_x.front() + (std::log10(v) - k_lo) / (k_hi - k_lo) * (tick_x.back() - tick_x.front()), 0.11) << v;  // px has 1 decimal
  }
  fs::remove_all(dir);
}

}  // namespace

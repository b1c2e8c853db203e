// Changing the data flips the verdict: a run whose classical foot drifts medially and whose modified
// foot drifts laterally (the opposite of the paper) must show claim 3 of experiments/paper.json as
// not confirmed, evaluated from the saved time series and shown by the report. On the same data the
// declared claims agree with the former C++ evaluator (tests/runner/legacy_findings.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "reports/report.h"
#include "io/io.h"
#include "runner/claims.h"
#include "tests/runner/legacy_findings.h"
#include "tests/reports/fixture.h"
#include "tests/reports/test_util.h"

namespace fs = std::filesystem;
using namespace talus::reports::testing;

namespace {

nlohmann::json paper_claims() {
  return talus::io::JsonDoc::load(fixture_source_dir() / "../../../experiments/paper.json").root()["claims"];
}

nlohmann::json evaluate(const fs::path& dir) {
  talus::runner::claims::RunFolderData data(dir);
  return talus::runner::claims::evaluate(paper_claims(), data);
}

// evaluates findings.json from the fixture's CSVs, writes the report, returns finding 3's table row
std::string verdict_of_finding3(bool flip, nlohmann::json& numbers) {
  fs::path dir = scratch(flip ? "flip-opposite" : "flip-paper");
  FixtureOptions opt;
  opt.render = false;
  opt.write_findings = false;
  opt.flip_ml_drift = flip;
  write_fixture(dir, opt);
  nlohmann::json f = evaluate(dir);
  {
    std::ofstream out(dir / "findings.json");
    out << f.dump(2) << "\n";
  }
  for (const auto& x : f["findings"])
    if (x["id"] == 3) numbers = x["numbers"];
  talus::reports::write_report(dir);
  XmlDoc d = parse_xml(slurp(dir / "index.html"));
  EXPECT_EQ(d.error, "");
  auto rows = d.by_class("tr", "finding");
  EXPECT_EQ(rows.size(), 9u);
  for (const Element* r : rows) {
    auto tds = d.within(*r, "td");
    if (!tds.empty() && tds[0]->text == "3") return r->attr("data-verdict");
  }
  return "(no row 3)";
}

TEST(ReportFindings, OppositeMediolateralDriftFlipsFinding3) {
  nlohmann::json paper, opposite;
  EXPECT_EQ(verdict_of_finding3(false, paper), "confirmed");
  EXPECT_EQ(verdict_of_finding3(true, opposite), "not confirmed");
  ASSERT_TRUE(paper.contains("mean_y_offset_classical_m")) << paper.dump();
  EXPECT_LT(paper["mean_y_offset_classical_m"].get<double>(), 0.0);
  EXPECT_GT(paper["mean_y_offset_modified_m"].get<double>(), 0.0);
  EXPECT_GT(opposite["mean_y_offset_classical_m"].get<double>(), 0.0);
  EXPECT_LT(opposite["mean_y_offset_modified_m"].get<double>(), 0.0);
}

}  // namespace

namespace {
TEST(ReportFindings, ClaimsAgreeWithTheFormerEvaluatorOnTheFixture) {
  for (bool flip : {false, true}) {
    fs::path dir = scratch(flip ? "legacy-opposite" : "legacy-paper");
    FixtureOptions opt;
    opt.render = false;
    opt.write_findings = false;
    opt.flip_ml_drift = flip;
    write_fixture(dir, opt);
    const nlohmann::json a = talus::testing::legacy::evaluate_findings(dir), b = evaluate(dir);
    ASSERT_EQ(a["findings"].size(), b["findings"].size());
    for (size_t i = 0; i < a["findings"].size(); ++i) {
      const auto &x = a["findings"][i], &y = b["findings"][i];
      EXPECT_EQ(x["verdict"], y["verdict"]) << "finding " << i + 1 << " flip " << flip;
      if (x["verdict"] == "not evaluated") continue;
      ASSERT_EQ(x["numbers"].size(), y["numbers"].size()) << x["numbers"].dump() << "\n" << y["numbers"].dump();
      for (auto it = x["numbers"].begin(); it != x["numbers"].end(); ++it) {
        const auto& v = y["numbers"][it.key()];
        if (it.value().is_number())
          EXPECT_LE(std::abs(it.value().get<double>() - v.get<double>()),
                    1e-12 * std::max(std::abs(it.value().get<double>()), std::abs(v.get<double>())))
              << it.key();
        else
          EXPECT_EQ(it.value(), v) << it.key();
      }
    }
  }
}
}  // namespace

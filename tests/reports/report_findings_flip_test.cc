// Changing the data flips the verdict: a run whose classical foot drifts medially and whose modified
// foot drifts laterally (the opposite of the paper) must show finding 3 as not confirmed, evaluated
// by the runner's evaluator from the saved time series and shown by the report.
#include <gtest/gtest.h>

#include <fstream>

#include "reports/report.h"
#include "runner/findings.h"
#include "tests/reports/fixture.h"
#include "tests/reports/test_util.h"

namespace fs = std::filesystem;
using namespace talus::reports::testing;

namespace {

// evaluates findings.json from the fixture's CSVs, writes the report, returns finding 3's table row
std::string verdict_of_finding3(bool flip, nlohmann::json& numbers) {
  fs::path dir = scratch(flip ? "flip-opposite" : "flip-paper");
  FixtureOptions opt;
  opt.render = false;
  opt.write_findings = false;
  opt.flip_ml_drift = flip;
  write_fixture(dir, opt);
  nlohmann::json f = talus::runner::evaluate_findings(dir);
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

// The paper's figures declared in experiments/paper.json give the same figure CSVs as the figures
// the report built in C++ before (tests/reports/legacy_figures.cpp), on a fresh run of the paper
// set: every figure is still there, with the same panels, series and plotted points. One bug is
// fixed on purpose: the energy-balance CSV names its quantity with its unit ("energy_balance [J]",
// from the quantity table) where the old code wrote "energy_balance".
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <map>

#include "reports/figures.h"
#include "reports/run_data.h"
#include "reports/svg_plot.h"
#include "tests/reports/legacy_figures.h"

namespace fs = std::filesystem;

namespace {

std::string run_paper(const fs::path& out) {
  const std::string cmd = std::string(TALUS_BINARY) + " run " + TALUS_SOURCE_ROOT + "/experiments/paper.json --no-render --jobs 2 --out " +
                          out.string() + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string text;
  char buf[4096];
  for (size_t n; (n = fread(buf, 1, sizeof buf, p)) > 0;) text.append(buf, n);
  return pclose(p) == 0 ? "" : text;
}

TEST(PaperFigures, DeclaredFiguresReproduceTheFormerCsvs) {
  const fs::path dir = fs::temp_directory_path() / ("talus-paper-figures-" + std::to_string(::getpid()));
  ASSERT_EQ(run_paper(dir), "");
  const talus::reports::RunData run = talus::reports::load_run(dir);
  const auto legacy = talus::reports::legacy::build_figures(run);
  const auto now = talus::reports::build_figures(run);
  std::map<std::string, std::string> csv;
  for (const auto& f : now) csv[f.fig.id] = talus::reports::svg::render_csv(f.fig);
  ASSERT_EQ(legacy.size(), 12u);
  EXPECT_EQ(now.size(), legacy.size());
  for (const auto& f : legacy) {
    SCOPED_TRACE(f.fig.id);
    ASSERT_TRUE(csv.count(f.fig.id)) << "figure " << f.fig.id << " is gone";
    std::string want = talus::reports::svg::render_csv(f.fig);
    if (f.fig.id == "energy-balance") {
      for (size_t p = 0; (p = want.find(",t [s],energy_balance,", p)) != std::string::npos; p += 10)
        want.replace(p, 22, ",t [s],energy_balance [J],");
    }
    EXPECT_GT(want.size(), 100u);
    EXPECT_TRUE(want == csv[f.fig.id]) << "first difference at byte "
                                       << std::mismatch(want.begin(), want.end(), csv[f.fig.id].begin(), csv[f.fig.id].end()).first - want.begin();
    // the same panels with the same titles and the same number of series
    const auto& g = *std::find_if(now.begin(), now.end(), [&](const auto& x) { return x.fig.id == f.fig.id; });
    ASSERT_EQ(g.fig.panels.size(), f.fig.panels.size());
    for (size_t i = 0; i < f.fig.panels.size(); ++i) {
      EXPECT_EQ(g.fig.panels[i].title, f.fig.panels[i].title);
      EXPECT_EQ(g.fig.panels[i].series.size(), f.fig.panels[i].series.size());
      EXPECT_EQ(g.fig.panels[i].log_y, f.fig.panels[i].log_y);
    }
    EXPECT_EQ(g.notes, f.notes);
  }
  fs::remove_all(dir);
}

}  // namespace

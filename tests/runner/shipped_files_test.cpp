// Every shipped experiment and model loads, and every case's model builds through the registries;
// the regression experiment's cases reproduce, to the last digit, the observed body's series
// (t, x..az) recorded in tests/baselines/regression before the registries replaced the loader's
// chain of type names (the same physics, the same floating-point operations).
#include <filesystem>

#include <gtest/gtest.h>

#include "io/io.h"
#include "runner/experiment.h"
#include "runner/model.h"
#include "runner/simulate.h"

namespace talus::runner {
namespace {

namespace fs = std::filesystem;
const fs::path kSrc = TALUS_TEST_SOURCE_DIR;

std::vector<fs::path> experiment_files() {
  std::vector<fs::path> out;
  for (const auto& e : fs::recursive_directory_iterator(kSrc / "experiments")) {
    if (e.path().extension() != ".json") continue;
    const json j = json::parse(io::read_file(e.path()));
    if (j.contains("studies")) out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(ShippedFiles, EveryExperimentAndEveryCaseModelLoads) {
  const auto files = experiment_files();
  ASSERT_GE(files.size(), 2u);
  for (const auto& f : files) {
    const Experiment e = load_experiment(f);
    for (const auto* c : e.all_cases()) {
      Errors errors;
      auto m = build_model(e.model_doc, c->model, errors);
      EXPECT_TRUE(m) << f << " " << c->dir();
      if (!m) continue;
      // every element's outputs are columns <element>.<output>
      const auto cols = timeseries_columns(*m->system);
      for (const auto& fe : m->system->forces())
        for (const auto& o : fe->output_names())
          EXPECT_NE(std::find(cols.begin(), cols.end(), fe->name + "." + o), cols.end());
    }
  }
}

TEST(ShippedFiles, RegressionCasesReproduceTheObservedBodyToTheLastDigit) {
  const Experiment e = load_experiment(kSrc / "experiments/regression.json");
  int compared = 0;
  for (const auto* c : e.all_cases()) {
    const fs::path base = kSrc / "tests/baselines/regression" / c->dir() / "timeseries.csv";
    ASSERT_TRUE(fs::exists(base)) << base;
    const io::Table ref = io::read_csv(base);
    const CaseResult r = run_case(*c, e.model_doc, true, c->horizon_s);
    ASSERT_TRUE(r.ok) << r.error;
    const io::Table now = io::parse_csv(r.timeseries_csv, c->dir());
    ASSERT_EQ(now.rows.size(), ref.rows.size()) << c->dir();
    for (const char* col : {"t", "x", "y", "z", "vx", "vy", "vz", "ax", "ay", "az"}) {
      const auto a = ref.series(col), b = now.series(col);
      for (size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << c->dir() << " " << col << " row " << i;
    }
    ++compared;
  }
  EXPECT_EQ(compared, 10);
}

}  // namespace
}  // namespace talus::runner

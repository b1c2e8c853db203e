// Each IFToMM benchmark shipped in experiments/benchmarks/ (docs/benchmarks.md) runs through the
// talus program and meets the criteria its experiment states: every claim of its findings.json is
// confirmed (A01 energy and period, A02 energy, singular positions and the exact one-degree-of-
// freedom trajectory, A03 the seven reference angles and the energy balance, A04 energy and
// motion, A05 energy balance and opening).
#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "io/io.h"
#include "tests/runner/shell.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

class Benchmark : public ::testing::TestWithParam<const char*> {};

TEST_P(Benchmark, EveryCriterionOfItsExperimentIsConfirmed) {
  const fs::path exp = fs::path(TALUS_TEST_SOURCE_DIR) / "experiments/benchmarks" / (std::string(GetParam()) + ".json");
  const fs::path out = fs::temp_directory_path() / ("talus-benchmark-" + std::string(GetParam()) + "-" + std::to_string(::getpid()));
  fs::remove_all(out);
  const auto r = talus::test::shell(std::string(TALUS_BINARY) + " run " + exp.string() + " --out " + out.string() +
                                    " --no-render --no-progress --log-level warn");
  ASSERT_EQ(r.rc, 0) << r.output;
  const json f = json::parse(talus::io::read_file(out / "findings.json"));
  ASSERT_FALSE(f.at("findings").empty());
  for (const json& c : f.at("findings")) {
    EXPECT_EQ(c.value("verdict", ""), "confirmed") << GetParam() << " " << c.value("id", "") << ": " << c.dump();
    std::printf("%s %s: %s\n", GetParam(), c.value("id", "").c_str(), c.value("verdict", "").c_str());
  }
  if (!HasFailure()) fs::remove_all(out);
}

INSTANTIATE_TEST_SUITE_P(IFToMM, Benchmark, ::testing::Values("a01", "a02", "a03", "a04", "a05"),
                         [](const ::testing::TestParamInfo<const char*>& i) { return std::string(i.param); });

}  // namespace

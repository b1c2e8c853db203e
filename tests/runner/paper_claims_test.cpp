// The claims declared in experiments/paper.json reproduce the paper's nine findings as the former
// C++ evaluator (tests/runner/legacy_findings.cpp) computes them from the same run folder: the same
// ids, statements, details, verdicts and numbers (within 1e-12 relative). The run is the whole paper
// set without pictures (about 10 s); `talus run` writes findings.json from the declared claims.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include <unistd.h>

#include "io/io.h"
#include "runner/claims.h"
#include "tests/runner/legacy_findings.h"
#include "tests/runner/shell.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const fs::path& paper_run() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / ("talus-paper-claims-" + std::to_string(::getpid()));
    const auto r = talus::test::shell(std::string(TALUS_BINARY) + " run " + TALUS_TEST_SOURCE_DIR +
                                      "/experiments/paper.json --no-render --jobs 2 --out " + d.string());
    EXPECT_EQ(r.rc, 0) << r.output;
    return d;
  }();
  static const struct Cleanup {
    ~Cleanup() { std::error_code ec; fs::remove_all(dir, ec); }
  } cleanup;
  return dir;
}

void expect_same(const json& want, const json& got, const std::string& where) {
  ASSERT_EQ(want.is_object(), got.is_object()) << where;
  ASSERT_EQ(want.size(), got.size()) << where << ": " << want.dump() << " vs " << got.dump();
  for (auto it = want.begin(); it != want.end(); ++it) {
    ASSERT_TRUE(got.contains(it.key())) << where << ": no number " << it.key();
    const json& g = got[it.key()];
    if (it.value().is_number()) {
      ASSERT_TRUE(g.is_number()) << where << "/" << it.key();
      const double a = it.value().get<double>(), b = g.get<double>();
      EXPECT_LE(std::abs(a - b), 1e-12 * std::max(std::abs(a), std::abs(b))) << where << "/" << it.key() << ": " << a << " vs " << b;
    } else {
      EXPECT_EQ(it.value(), g) << where << "/" << it.key();
    }
  }
}

void expect_same_findings(const json& legacy, const json& claims) {
  ASSERT_EQ(legacy["findings"].size(), 9u);
  ASSERT_EQ(claims["findings"].size(), 9u);
  for (size_t i = 0; i < 9; ++i) {
    const json &a = legacy["findings"][i], &b = claims["findings"][i];
    const std::string where = "finding " + a["id"].dump();
    EXPECT_EQ(a["id"], b["id"]) << where;
    EXPECT_EQ(a["statement"], b["statement"]) << where;
    EXPECT_EQ(a["verdict"], b["verdict"]) << where;
    if (a["verdict"] != "not evaluated") {
      EXPECT_EQ(a["detail"], b["detail"]) << where;
    }
    expect_same(a["numbers"], b["numbers"], where);
  }
}

TEST(PaperClaims, DeclaredClaimsGiveTheFindingsOfTheFormerEvaluator) {
  const fs::path& run = paper_run();
  const json legacy = talus::testing::legacy::evaluate_findings(run);
  const json written = talus::io::JsonDoc::load(run / "findings.json").root();
  expect_same_findings(legacy, written);
  // all nine evaluated; the counts add up
  EXPECT_EQ(written["summary"]["not_evaluated"], 0);
  EXPECT_EQ(written["summary"]["confirmed"].get<int>() + written["summary"]["not_confirmed"].get<int>(), 9);
}

TEST(PaperClaims, ClaimsOfMissingCasesAreNotEvaluated) {
  // only the free-motion study: claims 1-5 evaluated, 6, 7 and 9 not (8 needs the ROM cost runs too)
  const fs::path d = fs::temp_directory_path() / ("talus-paper-claims-free-" + std::to_string(::getpid()));
  const auto r = talus::test::shell(std::string(TALUS_BINARY) + " run " + TALUS_TEST_SOURCE_DIR +
                                    "/experiments/paper.json --no-render --study free-motion --out " + d.string());
  ASSERT_EQ(r.rc, 0) << r.output;
  const json f = talus::io::JsonDoc::load(d / "findings.json").root();
  const json legacy = talus::testing::legacy::evaluate_findings(d);
  for (size_t i = 0; i < 9; ++i) {
    EXPECT_EQ(f["findings"][i]["verdict"], legacy["findings"][i]["verdict"]) << i;
    EXPECT_EQ(f["findings"][i]["verdict"] == "not evaluated", i >= 5) << i;
  }
  EXPECT_EQ(f["summary"]["not_evaluated"], 4);
  fs::remove_all(d);
}

}  // namespace

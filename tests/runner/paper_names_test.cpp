// No source file outside tests/ and experiments/ names the paper: not its study or case ids, not
// its bodies or joints. The paper is data in experiments/. Files that still do are listed below
// with their owner, so that the list can only shrink: a listed file that no longer names the
// paper fails the test too (take it off the list).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

namespace fs = std::filesystem;

namespace {

// the paper's study and case ids, its observed body and its joint
const std::regex kPaperNames(R"(free-motion|range-of-motion|link-length|classical-damped|modified-damped|l0\.0(000|360|417|474)|main_foot|ankle)");

// still naming the paper, owned by other work (to be emptied)
const std::set<std::string> kKnown = {
    "bench/accuracy_bench.cpp",  // compares the paper's cases with a joint-coordinate formulation
    "bench/render_bench.cpp",    // renders the paper set
};

bool is_source(const fs::path& p) {
  static const std::set<std::string> ext = {".cpp", ".cc", ".h", ".hpp", ".c", ".mustache", ".css", ".cmake", ".sh", ".in", ".py"};
  return ext.count(p.extension().string()) || p.filename() == "CMakeLists.txt";
}

TEST(PaperNames, NoSourceOutsideTestsAndExperimentsNamesThePaper) {
  const fs::path root = TALUS_TEST_SOURCE_DIR;
  std::set<std::string> hit_files;
  std::string unexpected;
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator(); ++it) {
    const fs::path rel = fs::relative(it->path(), root);
    const std::string top = rel.begin()->string();
    if (it->is_directory() && (top == "tests" || top == "experiments" || top[0] == '.' || top.rfind("build", 0) == 0 || top == "runs")) {
      it.disable_recursion_pending();
      continue;
    }
    if (!it->is_regular_file() || !is_source(rel)) continue;
    std::ifstream in(it->path());
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
      std::smatch m;
      if (!std::regex_search(line, m, kPaperNames)) continue;
      hit_files.insert(rel.string());
      if (!kKnown.count(rel.string())) unexpected += rel.string() + ":" + std::to_string(n) + ": " + m.str() + "\n";
    }
  }
  EXPECT_EQ(unexpected, "") << "source files naming the paper:\n" << unexpected;
  for (const std::string& k : kKnown) EXPECT_TRUE(hit_files.count(k)) << k << " no longer names the paper: take it off the list";
  EXPECT_GT(hit_files.size(), 0u);  // the pattern works: the known files are found
}

// the pattern finds what it is meant to find
TEST(PaperNames, ThePatternFindsEachName) {
  for (const char* s : {"\"free-motion\"", "range-of-motion/x", "link-length", "classical-damped", "modified-damped", "l0.0417",
                        "body(\"main_foot\")", "joints/ankle/type"})
    EXPECT_TRUE(std::regex_search(std::string(s), kPaperNames)) << s;
  for (const char* s : {"motion", "range", "link_length_m", "modified_universal", "l0.0500"})
    EXPECT_FALSE(std::regex_search(std::string(s), kPaperNames)) << s;
}

}  // namespace

// A light start (README "Design notes: a light start"): `talus --help` and a numerics-only run map
// none of the rendering stack, nor MuJoCo; a command of a module loads that module (and its
// libraries); every listed subcommand is the one its module registers; a missing module is named.
// What the dynamic loader maps is read from its own trace (LD_DEBUG=files), not timed.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "shell.h"

namespace {

namespace fs = std::filesystem;
using talus::test::shell;

const std::string T = TALUS_BINARY;

// the files of the dynamic loader's trace: one "file=NAME [0];  needed by ..." or "... dynamically loaded by ..." per object
std::vector<std::string> mapped(const std::string& cmd) {
  const auto o = shell("LD_DEBUG=files " + cmd);
  std::vector<std::string> files;
  std::istringstream in(o.output);
  for (std::string line; std::getline(in, line);) {
    const size_t at = line.find("file=");
    if (at == std::string::npos || (line.find("needed by") == std::string::npos && line.find("loaded by") == std::string::npos))
      continue;
    files.push_back(line.substr(at + 5, line.find_first_of(" [", at + 5) - at - 5));
  }
  return files;
}

bool maps(const std::vector<std::string>& files, const std::string& part) {
  for (const auto& f : files)
    if (f.find(part) != std::string::npos) return true;
  return false;
}

const std::vector<std::string> kHeavy = {"libOSMesa", "libEGL", "libLLVM", "libavcodec", "libavformat", "libswscale",
                                          "libassimp", "libpng", "libmujoco", "libexpat", "render.so", "check.so",
                                          "interop.so"};

TEST(LightStart, HelpAndANumericsOnlyRunMapNoRenderingStackNorMuJoCo) {
  const fs::path out = fs::temp_directory_path() / ("talus-light-start-" + std::to_string(::getpid()));
  fs::remove_all(out);
  const auto help = mapped(T + " --help");
  const auto run = mapped(T + " run " TALUS_TEST_SOURCE_DIR "/experiments/regression.json --no-render --no-cost --jobs 1 "
                          "--no-progress --log-level warn --out " + out.string());
  ASSERT_TRUE(fs::exists(out / "manifest.json")) << "the numerics-only run wrote no run";
  fs::remove_all(out);
  ASSERT_TRUE(maps(help, "libstdc++")) << "no trace of the dynamic loader";
  ASSERT_TRUE(maps(run, "libsundials_cvode")) << "no trace of the dynamic loader";
  for (const auto& lib : kHeavy) {
    EXPECT_FALSE(maps(help, lib)) << "talus --help maps " << lib;
    EXPECT_FALSE(maps(run, lib)) << "talus run --no-render maps " << lib;
  }
}

TEST(LightStart, ACommandOfAModuleLoadsThatModuleAlone) {
  const auto render = mapped(T + " render --help");
  EXPECT_TRUE(maps(render, "lib/talus/render.so"));
  EXPECT_TRUE(maps(render, "libOSMesa"));
  EXPECT_TRUE(maps(render, "libavcodec"));
  EXPECT_FALSE(maps(render, "libmujoco"));
  const auto exp = mapped(T + " export mjcf --help");
  EXPECT_TRUE(maps(exp, "lib/talus/interop.so"));
  EXPECT_TRUE(maps(exp, "libmujoco"));
  EXPECT_FALSE(maps(exp, "libOSMesa"));
  const auto check = mapped(T + " check --help");
  EXPECT_TRUE(maps(check, "lib/talus/check.so"));
  EXPECT_FALSE(maps(check, "libOSMesa"));
  EXPECT_FALSE(maps(check, "libmujoco"));
}

// `talus --help` lists the modules' subcommands from a table in the executable; each must be the
// one the module registers: its own --help (module loaded) opens with the same description
TEST(LightStart, EveryListedSubcommandIsTheOneItsModuleRegisters) {
  const auto top = shell(T + " --help");
  ASSERT_EQ(top.rc, 0) << top.output;
  std::istringstream in(top.output.substr(top.output.find("Subcommands:")));
  std::string line;
  std::getline(in, line);
  int listed = 0;
  while (std::getline(in, line)) {
    if (line.size() < 3 || line[0] != ' ') break;
    std::istringstream words(line);
    std::string name;
    words >> name;
    std::string description;
    std::getline(words, description);
    description.erase(0, description.find_first_not_of(' '));
    const auto sub = shell(T + " " + name + " --help");
    EXPECT_EQ(sub.rc, 0) << name << ": " << sub.output;
    EXPECT_EQ(sub.output.substr(0, sub.output.find('\n')), description) << "talus --help lists " << name << " otherwise";
    ++listed;
  }
  EXPECT_EQ(listed, 8) << top.output;  // run merge verify render report check export import
}

// a talus without its modules (copied alone) still runs the numerics and names the missing module
TEST(LightStart, AMissingModuleIsNamedAndTheRestWorks) {
  const fs::path dir = fs::temp_directory_path() / ("talus-no-modules-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy_file(T, dir / "talus");
  const std::string alone = (dir / "talus").string();
  EXPECT_EQ(shell(alone + " --help").rc, 0);
  const auto r = shell(alone + " render " + dir.string());
  EXPECT_EQ(r.rc, 70) << r.output;
  EXPECT_NE(r.output.find("the module render.so of talus is missing (looked in " + (dir / "lib/talus").string()), std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("internal error"), std::string::npos) << r.output;
  const auto n = shell(alone + " run " TALUS_TEST_SOURCE_DIR "/experiments/regression.json --no-render --no-cost --jobs 1 "
                       "--no-progress --log-level warn --out " + (dir / "run").string());
  EXPECT_EQ(n.rc, 0) << n.output;
  const auto w = shell(alone + " run " TALUS_TEST_SOURCE_DIR "/experiments/regression.json --no-cost --jobs 1 "
                       "--no-progress --log-level warn --out " + (dir / "run2").string());
  EXPECT_EQ(w.rc, 70) << w.output;
  EXPECT_FALSE(fs::exists(dir / "run2")) << "a run that cannot render wrote a folder";
  fs::remove_all(dir);
}

// the texts of the output rows and the figures' tables are formatted on threads of their own
// where one can be started (runner/simulate.cpp RowTexts, reports/report.cpp FigureTables) and by
// the calling thread otherwise: every file is the same either way (but the manifest and the page,
// which give wall times), also with two cases at once
TEST(LightStart, TheTextsAreTheSameWhetherThreadsOfTheirOwnFormatThemOrNot) {
  const fs::path dir = fs::temp_directory_path() / ("talus-row-texts-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const std::string run = T + " run " TALUS_TEST_SOURCE_DIR "/experiments/regression.json --no-render --no-cost --no-progress "
                          "--log-level warn --out ";
  const auto threaded = shell(run + (dir / "threaded").string() + " --jobs 2");
  ASSERT_EQ(threaded.rc, 0) << threaded.output;
  const auto alone = shell("TALUS_FAULT_AT=threads " + run + (dir / "alone").string() + " --jobs 1");
  ASSERT_EQ(alone.rc, 0) << alone.output;
  auto text = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  };
  int row_texts = 0, tables = 0, files = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir / "threaded")) {
    if (!e.is_regular_file()) continue;
    const std::string name = e.path().filename().string();
    if (name == "manifest.json" || name == "index.html") continue;
    const fs::path rel = e.path().lexically_relative(dir / "threaded");
    const std::string a = text(e.path());
    EXPECT_TRUE(a == text(dir / "alone" / rel)) << rel << " differs";
    ++files;
    if (name == "timeseries.csv" || name == "timeseries.sto" || name == "coordinates.mot" || name == "poses.csv") {
      EXPECT_GT(a.size(), 1000u) << rel;
      ++row_texts;
    }
    if (rel.parent_path() == "figures" && e.path().extension() == ".csv") ++tables;
  }
  EXPECT_EQ(row_texts, 40);  // 10 cases, 4 texts each
  EXPECT_GT(tables, 10);
  EXPECT_GT(files, row_texts + 2 * tables);
  fs::remove_all(dir);
}

}  // namespace

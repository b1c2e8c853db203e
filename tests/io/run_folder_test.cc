// The run folder's cost.csv: what the writer writes the reader reads back, every counter and the
// status; a malformed file is refused naming the file and the line. Text CSV cells, OpenSim storage
// files, the manifest's case list, the run's files by case, and which folders talus may replace.
#include <gtest/gtest.h>

#include <functional>

#include "io/run_folder.h"
#include "tests/io/test_util.h"

namespace rf = talus::io::run_folder;
using nlohmann::json;

TEST(RunFolder, CostCsvReadsBackWhatWasWritten) {
  const json cost = json::array(
      {{{"study", "s"}, {"case", "a"}, {"horizon_s", 1.0}, {"status", "ok"}, {"wall_s", 0.125},
        {"counters", {{"nfe", 120}, {"nfe_ls", 40}, {"nsteps", 90}, {"nje", 4}, {"netf", 3}, {"nni", 118}, {"nncf", 0}}}},
       {{"study", "s"}, {"case", "b"}, {"horizon_s", 0.5}, {"status", "failed"}, {"wall_s", 2.0},
        {"counters", {{"nfe", 7}, {"nfe_ls", 1}, {"nsteps", 2}, {"nje", 1}, {"netf", 0}, {"nni", 6}, {"nncf", 1}}}}});
  const std::string text = rf::cost_csv(cost);
  EXPECT_EQ(text.substr(0, text.find('\n')), "study,case,horizon_s,nfe,nfe_ls,nsteps,nje,netf,nni,nncf,wall_s,status");
  const auto rows = rf::parse_cost_csv(text, "cost.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].study, "s");
  EXPECT_EQ(rows[0].id, "a");
  EXPECT_EQ(rows[0].status, "ok");
  EXPECT_EQ(rows[0].horizon_s, 1.0);
  EXPECT_EQ(rows[0].counters.at("nfe"), 120);
  EXPECT_EQ(rows[0].counters.at("nfe_ls"), 40);
  EXPECT_EQ(rows[0].counters.at("wall_s"), 0.125);
  EXPECT_EQ(rows[1].status, "failed");
  EXPECT_EQ(rows[1].horizon_s, 0.5);
  EXPECT_EQ(rows[1].counters.at("nncf"), 1);
  EXPECT_EQ(rf::case_dir("s", "a"), "s/a");
}

TEST(RunFolder, MalformedCostCsvNamesFileAndLine) {
  const std::string head = "study,case,horizon_s,nfe,nfe_ls,nsteps,nje,netf,nni,nncf,wall_s,status\n";
  try {
    rf::parse_cost_csv(head + "s,a,1,2,3,4,5,6,7,8,0.1,ok\ns,b,1,x,3,4,5,6,7,8,0.1,ok\n", "RUN/cost.csv");
    FAIL() << "accepted a non-number";
  } catch (const talus::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("RUN/cost.csv:3: column nfe: expected a number, got \"x\""), std::string::npos) << e.what();
  }
  try {
    rf::parse_cost_csv(head + "s,a,1,2\n", "RUN/cost.csv");
    FAIL() << "accepted a short row";
  } catch (const talus::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("RUN/cost.csv:2: expected 12 cells, got 4"), std::string::npos) << e.what();
  }
  try {
    rf::parse_cost_csv("a,b\n1,2\n", "RUN/cost.csv");
    FAIL() << "accepted a file without the columns";
  } catch (const talus::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("RUN/cost.csv:1: expected the columns"), std::string::npos) << e.what();
  }
}

namespace {
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const talus::Error& e) {
    return e.what();
  }
  return "no error";
}
}  // namespace

TEST(TextCsv, QuotedCellsAndLineNumbers) {
  const auto t = talus::io::parse_text_csv("id,text\n\na,\"x, y\"\nb,\"say \"\"hi\"\"\nover two lines\"\nc,3\n", "t.csv");
  ASSERT_EQ(t.columns, (std::vector<std::string>{"id", "text"}));
  ASSERT_EQ(t.rows.size(), 3u);
  EXPECT_EQ(t.rows[0][1], "x, y");
  EXPECT_EQ(t.rows[1][1], "say \"hi\"\nover two lines");
  EXPECT_EQ(t.lines, (std::vector<int>{3, 4, 6}));  // a blank line is no row; a quoted line break counts
  EXPECT_NE(error_of([] { talus::io::parse_text_csv("a,b\n1,\"2\n3,4\n", "t.csv"); }).find("t.csv:2: a quoted cell is not closed"),
            std::string::npos);
  EXPECT_NE(error_of([] { talus::io::parse_text_csv("a,b\n\n1,2,3\n", "t.csv"); }).find("t.csv:3: expected 2 cells, got 3"),
            std::string::npos);
  double v = 0;
  EXPECT_TRUE(talus::io::parse_number("-1.5e3", v));
  EXPECT_EQ(v, -1500.0);
  EXPECT_FALSE(talus::io::parse_number("1.5 m", v));
  EXPECT_FALSE(talus::io::parse_number("", v));
}

TEST(RunFolder, StorageHeaderAndTable) {
  talus::io::test::ScratchDir d;
  talus::io::write_file(d / "a.sto", "name\r\nnRows=2\r\nendheader\r\ntime\tx\n0\t1.5\n0.5\t-2\n");
  const rf::Storage s = rf::read_storage(d / "a.sto");
  EXPECT_EQ(s.header, (std::vector<std::string>{"name", "nRows=2"}));
  EXPECT_EQ(s.table.columns, (std::vector<std::string>{"time", "x"}));
  EXPECT_EQ(s.table.series("x"), (std::vector<double>{1.5, -2.0}));
  talus::io::write_file(d / "b.sto", "name\ntime\tx\n0\t1\n");
  EXPECT_NE(error_of([&] { rf::read_storage(d / "b.sto"); }).find("b.sto: no \"endheader\" line"), std::string::npos);
  talus::io::write_file(d / "c.sto", "endheader\nt\tx\n0\t1\n");
  EXPECT_NE(error_of([&] { rf::read_storage(d / "c.sto"); }).find("c.sto: no \"time\" column"), std::string::npos);
}

TEST(RunFolder, ManifestCasesAndFilesByCase) {
  talus::io::test::ScratchDir d;
  talus::io::write_file(d / "manifest.json",
                        R"({"cases": [{"study": "s", "case": "a", "status": "ok", "solver": {"rtol": 1e-8, "atol": 1e-9}},
                                      {"study": "s", "case": "b", "dir": "s/b"}]})");
  talus::io::write_file(d / "s/a/timeseries.csv", "t\n0\n");
  talus::io::write_file(d / "s/b/poses.csv", "t\n0\n");
  talus::io::write_file(d / "cost.csv", "");
  talus::io::write_file(d / ".check/check.json", "{}");
  const rf::RunFolder r = rf::read_run_folder(d.path);
  ASSERT_EQ(r.cases.size(), 2u);
  EXPECT_EQ(r.cases[0].id, "s/a");
  EXPECT_EQ(r.cases[0].status, "ok");
  EXPECT_TRUE(r.cases[0].has_solver);
  EXPECT_EQ(r.cases[0].solver_rtol, 1e-8);
  EXPECT_FALSE(r.cases[1].has_solver);
  ASSERT_NE(r.find("s/b"), nullptr);
  EXPECT_EQ(r.find("s/c"), nullptr);
  const rf::FileSets f = rf::split_files(r);
  EXPECT_EQ(f.by_case.at("s/a"), (std::vector<std::string>{"timeseries.csv"}));
  EXPECT_EQ(f.by_case.at("s/b"), (std::vector<std::string>{"poses.csv"}));
  EXPECT_EQ(f.run, (std::vector<std::string>{"cost.csv", "manifest.json"}));  // .check/ left out

  talus::io::write_file(d / "manifest.json", "{\"cases\": [{\"study\": \"s\", \"case\": \"a\", \"dir\": \"../x\"}]}");
  EXPECT_NE(error_of([&] { rf::read_run_folder(d.path); }).find("manifest.json:1:47: /cases/0/dir: expected a folder inside the run folder"),
            std::string::npos)
      << error_of([&] { rf::read_run_folder(d.path); });
  talus::io::write_file(d / "manifest.json", "{\"cases\": [{\"study\": \"s\", \"case\": \"a\"}, {\"study\": \"s\", \"case\": \"a\"}]}");
  EXPECT_NE(error_of([&] { rf::read_run_folder(d.path); }).find("/cases/1: case s/a listed twice"), std::string::npos);
  EXPECT_NE(error_of([&] { rf::read_run_folder(d / "none"); }).find("no such run folder"), std::string::npos);
}

TEST(RunFolder, IsTalusFolder) {
  talus::io::test::ScratchDir d;
  std::string why;
  EXPECT_TRUE(rf::is_talus_folder(d / "absent", &why));
  std::filesystem::create_directory(d / "empty");
  EXPECT_TRUE(rf::is_talus_folder(d / "empty", &why));
  talus::io::write_file(d / "talus/manifest.json", R"({"program": {"name": "talus"}})");
  EXPECT_TRUE(rf::is_talus_folder(d / "talus", &why));
  talus::io::write_file(d / "other/manifest.json", R"({"program": {"name": "other"}})");
  EXPECT_FALSE(rf::is_talus_folder(d / "other", &why));
  EXPECT_NE(why.find("not written by talus"), std::string::npos) << why;
  talus::io::write_file(d / "photos/a.jpg", "x");
  EXPECT_FALSE(rf::is_talus_folder(d / "photos", &why));
  EXPECT_NE(why.find("holds files but no manifest.json"), std::string::npos) << why;
  talus::io::write_file(d / "broken/manifest.json", "{");
  EXPECT_FALSE(rf::is_talus_folder(d / "broken", &why));
  EXPECT_NE(why.find("cannot read"), std::string::npos) << why;
  EXPECT_FALSE(rf::is_talus_folder(d / "photos/a.jpg", &why));
  EXPECT_NE(why.find("not a folder"), std::string::npos) << why;
  std::filesystem::create_directory_symlink(d / "talus", d / "link");
  EXPECT_FALSE(rf::is_talus_folder(d / "link", &why));
  EXPECT_NE(why.find("symbolic link"), std::string::npos) << why;
}

// The run folder's cost.csv: what the writer writes the reader reads back, every counter and the
// status; a malformed file is refused naming the file and the line.
#include <gtest/gtest.h>

#include "io/run_folder.h"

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

// The claim vocabulary on hand-made series with known answers; every registry entry is exercised
// (the test fails when a metric or test is added without a case here); a claim flips when its data
// contradict it; absent cases give "not evaluated", counted apart; malformed claims are refused.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <set>

#include "runner/claims.h"

namespace c = talus::runner::claims;
using nlohmann::json;

namespace {

class MemoryData : public c::Data {
 public:
  std::map<std::string, talus::io::Table> tables;
  std::optional<std::vector<c::CostRow>> rows;
  const talus::io::Table* series(const std::string& id) override {
    auto it = tables.find(id);
    return it == tables.end() ? nullptr : &it->second;
  }
  const std::vector<c::CostRow>* cost() override { return rows ? &*rows : nullptr; }
  void add(const std::string& id, const std::vector<std::string>& cols, const std::vector<std::vector<double>>& by_col) {
    talus::io::Table t;
    t.columns = cols;
    for (size_t i = 0; i < by_col[0].size(); ++i) {
      std::vector<double> r;
      for (const auto& col : by_col) r.push_back(col[i]);
      t.rows.push_back(r);
    }
    tables[id] = t;
  }
};

// t = 0..4; y = 1, 3, 0, -2, 2; lon = 10, 350, 90, 200, 44; m = 0, 1, 1, 0, 1
MemoryData sample() {
  MemoryData d;
  d.add("s/a", {"t", "y", "lon", "m", "e"},
        {{0, 1, 2, 3, 4}, {1, 3, 0, -2, 2}, {10, 350, 90, 200, 44}, {0, 1, 1, 0, 1}, {10, 9, 7, 6, 6}});
  d.add("s/b", {"t", "y", "lon", "m", "e"},
        {{0, 1, 2, 3, 4}, {-1, -3, 0, 2, -2}, {0, 0, 0, 0, 0}, {0, 0, 0, 0, 0}, {4, 0, 0, 0, 3}});
  d.rows = std::vector<c::CostRow>{{"s", "a", "ok", 1.0, {{"nfe", 100}, {"nfe_ls", 20}}},
                                   {"s", "a", "ok", 5.0, {{"nfe", 400}, {"nfe_ls", 80}}},
                                   {"s", "b", "failed", 1.0, {{"nfe", 7}, {"nfe_ls", 1}}}};
  return d;
}

json eval(MemoryData& d, const json& spec, const json& numbers = json::object()) {
  c::Evaluator ev(d, numbers);
  return ev.value(spec);
}

// name -> (spec, expected value) for every metric of the registry
std::vector<std::tuple<std::string, json, json>> metric_cases() {
  const json sector = {{"column", "lon"}, {"within", 45}, {"of", 0}, {"period", 360}};
  return {
      {"range", {{"metric", "range"}, {"case", "s/a"}, {"column", "y"}}, 5.0},
      {"range", {{"metric", "range"}, {"case", "s/a"}, {"column", "y"}, {"where", sector}}, 2.0},  // rows 0, 1, 4: 1, 3, 2
      {"mean_offset", {{"metric", "mean_offset"}, {"case", "s/a"}, {"column", "y"}}, (0 + 2 - 1 - 3 + 1) / 5.0},
      {"max", {{"metric", "max"}, {"case", "s/a"}, {"column", "y"}}, 3.0},
      {"max", {{"metric", "max"}, {"case", "s/a"}, {"column", "y"}, {"where", {{"column", "m"}, {"op", "<=" }, {"value", 0}}}}, 1.0},
      {"min", {{"metric", "min"}, {"case", "s/a"}, {"column", "y"}}, -2.0},
      {"max_abs", {{"metric", "max_abs"}, {"case", "s/b"}, {"column", "y"}}, 3.0},
      {"rms", {{"metric", "rms"}, {"case", "s/a"}, {"column", "y"}}, std::sqrt((1 + 9 + 0 + 4 + 4) / 5.0)},
      {"max_drop", {{"metric", "max_drop"}, {"case", "s/a"}, {"column", "e"}}, 4.0},
      {"max_drop", {{"metric", "max_drop"}, {"case", "s/a"}, {"column", "e"}, {"where", {{"column", "m"}, {"op", ">"}, {"value", 0}}}}, 4.0},
      {"max_drop", {{"metric", "max_drop"}, {"case", "s/b"}, {"column", "e"}, {"where", {{"column", "t"}, {"op", ">", }, {"value", 3.5}}}}, 1.0},
      // s/a's y at t = 4 is 2, above its start 1: no drop at all, 0
      {"max_drop", {{"metric", "max_drop"}, {"case", "s/a"}, {"column", "y"}, {"where", {{"column", "t"}, {"op", ">"}, {"value", 3.5}}}}, 0.0},
      {"max_abs_offset", {{"metric", "max_abs_offset"}, {"case", "s/b"}, {"column", "e"}}, 4.0},
      {"max_abs_offset", {{"metric", "max_abs_offset"}, {"case", "s/b"}, {"column", "e"}, {"where", {{"column", "t"}, {"op", ">", }, {"value", 3.5}}}}, 1.0},
      {"value_at", {{"metric", "value_at"}, {"case", "s/a"}, {"column", "y"}, {"time_s", 2.5}}, -2.0},
      {"value_at", {{"metric", "value_at"}, {"case", "s/a"}, {"column", "y"}, {"from_end_s", 0}}, 2.0},
      {"value_at", {{"metric", "value_at"}, {"case", "s/a"}, {"column", "y"}, {"from_end_s", 3}}, 3.0},
      {"first_time", {{"metric", "first_time"}, {"case", "s/a"}, {"when", {{"column", "y"}, {"op", ">=" }, {"value", 2}}}}, 1.0},
      // y >= 2 in the sector |lon| <= 45 (mod 360): rows 1 (350) and 4 (44); row 1 first
      {"first_time", {{"metric", "first_time"}, {"case", "s/a"}, {"when", json::array({{{"column", "y"}, {"op", ">="}, {"value", 2}}, sector})}}, 1.0},
      {"first_time", {{"metric", "first_time"}, {"case", "s/a"}, {"when", {{"column", "y"}, {"op", ">"}, {"value", 9}}}}, nullptr},
      {"count_entries", {{"metric", "count_entries"}, {"case", "s/a"}, {"when", {{"column", "m"}, {"op", ">"}, {"value", 0}}}}, 2},
      // e: 10 9 7 6 6, end 6, start 10: first e - 6 <= 0.5 * 4 is t = 2 (7 - 6 = 1)
      {"settling_time", {{"metric", "settling_time"}, {"case", "s/a"}, {"column", "e"}, {"fraction", 0.5}}, 2.0},
      {"correlation", {{"metric", "correlation"}, {"cases", {"s/a", "s/b"}}, {"column", "y"}}, -1.0},
      // |y_a - y_b| = 2, 6, 0, 4, 4; with e: (6, 2), (9, 6)... the 2-d distance at row 1 is hypot(6, 9)
      {"max_distance", {{"metric", "max_distance"}, {"cases", {"s/a", "s/b"}}, {"columns", {"y"}}}, 6.0},
      {"max_distance", {{"metric", "max_distance"}, {"cases", {"s/a", "s/b"}}, {"columns", {"y", "e"}}}, std::hypot(6.0, 9.0)},
      {"counter", {{"metric", "counter"}, {"case", "s/a"}, {"horizon_s", 1}, {"counters", {"nfe", "nfe_ls"}}}, 120.0},
      {"counter", {{"metric", "counter"}, {"case", "s/a"}, {"horizon_s", 5}, {"counters", {"nfe"}}}, 400.0},
      {"ratio", {{"metric", "ratio"}, {"of", {3, 4}}}, 0.75},
      {"difference", {{"metric", "difference"}, {"of", {3, 4.5}}}, -1.5},
      {"max_of", {{"metric", "max_of"}, {"of", {3, -4, 2}}}, 3.0},
      {"min_of", {{"metric", "min_of"}, {"of", {3, -4, 2}}}, -4.0},
      {"abs", {{"metric", "abs"}, {"of", -2.5}}, 2.5},
  };
}

std::vector<std::tuple<std::string, json, bool>> test_cases() {
  const json y_a = {{"metric", "mean_offset"}, {"case", "s/a"}, {"column", "y"}};  // -0.2
  const json y_b = {{"metric", "mean_offset"}, {"case", "s/b"}, {"column", "y"}};  // +0.2
  return {
      {">", {{"test", ">"}, {"a", 2}, {"b", 1}}, true},
      {">", {{"test", ">"}, {"a", 2}, {"b", 1}, {"times", 3}}, false},
      {">", {{"test", ">"}, {"a", nullptr}, {"b", 1}}, false},
      {"<", {{"test", "<"}, {"a", y_a}, {"b", 0}}, true},
      {"<", {{"test", "<"}, {"a", y_b}, {"b", 0}}, false},
      {">=", {{"test", ">="}, {"a", 1}, {"b", 1}}, true},
      {">=", {{"test", ">="}, {"a", 0.5}, {"b", 1}}, false},
      {"<=", {{"test", "<="}, {"a", 1}, {"b", 1}}, true},
      {"<=", {{"test", "<="}, {"a", 2}, {"b", 1}}, false},
      {"same_sign", {{"test", "same_sign"}, {"a", -1}, {"b", -3}}, true},
      {"same_sign", {{"test", "same_sign"}, {"a", y_a}, {"b", y_b}}, false},
      {"same_sign", {{"test", "same_sign"}, {"a", 0}, {"b", 0}}, false},
      {"opposite_sign", {{"test", "opposite_sign"}, {"a", y_a}, {"b", y_b}}, true},
      {"opposite_sign", {{"test", "opposite_sign"}, {"a", 1}, {"b", 2}}, false},
      {"within", {{"test", "within"}, {"a", 0.75}, {"b", 0.73}, {"tolerance", 0.1}}, true},
      {"within", {{"test", "within"}, {"a", 0.9}, {"b", 0.73}, {"tolerance", 0.1}}, false},
      {"monotone", {{"test", "monotone"}, {"values", {1, 2, 3}}}, true},
      {"monotone", {{"test", "monotone"}, {"values", {1, 2, 2}}}, false},
      {"monotone", {{"test", "monotone"}, {"values", {1, 2, 2}}, {"strict", false}}, true},
      {"monotone", {{"test", "monotone"}, {"values", {3, 2, 1}}, {"direction", "decreasing"}}, true},
      // max y over the ordered cases: a 3, b 2
      {"monotone", {{"test", "monotone"}, {"each", {{"metric", "max"}, {"column", "y"}}}, {"cases", {"s/a", "s/b"}}, {"direction", "decreasing"}}, true},
      {"monotone", {{"test", "monotone"}, {"each", {{"metric", "max"}, {"column", "y"}}}, {"cases", {"s/a", "s/b"}}}, false},
      {"all", {{"test", "all"}, {"of", {true, {{"test", ">"}, {"a", 1}, {"b", 0}}}}}, true},
      {"all", {{"test", "all"}, {"of", {true, false}}}, false},
      {"any", {{"test", "any"}, {"of", {false, true}}}, true},
      {"any", {{"test", "any"}, {"of", {false, false}}}, false},
      {"not", {{"test", "not"}, {"of", false}}, true},
      {"not", {{"test", "not"}, {"of", true}}, false},
  };
}

TEST(Claims, EveryMetricGivesTheKnownAnswer) {
  MemoryData d = sample();
  std::set<std::string> covered;
  for (const auto& [name, spec, want] : metric_cases()) {
    SCOPED_TRACE(spec.dump());
    EXPECT_TRUE(c::validate(json::array({{{"id", "x"}, {"statement", "s"}, {"numbers", {{"v", spec}}}, {"test", true}}})).empty());
    const json got = eval(d, spec);
    if (want.is_null()) {
      EXPECT_TRUE(got.is_null()) << got.dump();
    } else {
      ASSERT_TRUE(got.is_number()) << got.dump();
      EXPECT_NEAR(got.get<double>(), want.get<double>(), 1e-12);
      if (want.is_number_integer()) {
        EXPECT_TRUE(got.is_number_integer());
      }
    }
    covered.insert(name);
  }
  for (const c::Entry& e : c::metrics()) {
    EXPECT_TRUE(covered.count(e.name)) << "metric " << e.name << " has no test case";
    EXPECT_FALSE(e.doc.empty()) << e.name;
  }
}

TEST(Claims, EveryTestGivesTheKnownAnswer) {
  MemoryData d = sample();
  std::set<std::string> covered;
  for (const auto& [name, spec, want] : test_cases()) {
    SCOPED_TRACE(spec.dump());
    EXPECT_TRUE(c::validate(json::array({{{"id", "x"}, {"statement", "s"}, {"test", spec}}})).empty());
    const json got = eval(d, spec);
    ASSERT_TRUE(got.is_boolean()) << got.dump();
    EXPECT_EQ(got.get<bool>(), want);
    covered.insert(name);
  }
  for (const c::Entry& e : c::tests()) {
    EXPECT_TRUE(covered.count(e.name)) << "test " << e.name << " has no test case";
    EXPECT_FALSE(e.doc.empty()) << e.name;
  }
}

// a claim: "a drifts below its start and b above it" (mean offsets of opposite sign)
json drift_claim() {
  return json::array({{{"id", "drift"},
                       {"statement", "a drifts down, b up"},
                       {"numbers",
                        {{"a_offset", {{"metric", "mean_offset"}, {"case", "s/a"}, {"column", "y"}}},
                         {"b_offset", {{"metric", "mean_offset"}, {"case", "s/b"}, {"column", "y"}}}}},
                       {"test",
                        {{"test", "all"},
                         {"of", {{{"test", "<"}, {"a", "a_offset"}, {"b", 0}}, {{"test", ">"}, {"a", "b_offset"}, {"b", 0}}}}}}}});
}

TEST(Claims, AClaimFlipsWhenItsDataContradictIt) {
  MemoryData d = sample();
  json r = c::evaluate(drift_claim(), d);
  ASSERT_EQ(r["findings"].size(), 1u);
  EXPECT_EQ(r["findings"][0]["verdict"], "confirmed");
  EXPECT_NEAR(r["findings"][0]["numbers"]["a_offset"].get<double>(), -0.2, 1e-15);
  // mirror both drifts: a now rises, b falls
  for (auto* t : {&d.tables["s/a"], &d.tables["s/b"]})
    for (auto& row : t->rows) row[1] = -row[1];
  r = c::evaluate(drift_claim(), d);
  EXPECT_EQ(r["findings"][0]["verdict"], "not confirmed");
  EXPECT_NEAR(r["findings"][0]["numbers"]["a_offset"].get<double>(), 0.2, 1e-15);
  EXPECT_EQ(r["summary"]["not_confirmed"], 1);
  EXPECT_EQ(r["summary"]["confirmed"], 0);
}

TEST(Claims, AbsentCasesAreNotEvaluatedAndCountedApart) {
  MemoryData d = sample();
  d.tables.erase("s/b");
  json claims = drift_claim();
  claims.push_back({{"id", "cost"},
                    {"statement", "cost"},
                    {"numbers",
                     {{"n", {{"metric", "counter"}, {"case", "s/a"}, {"horizon_s", 1}, {"counters", {"nfe"}}}},
                      // a failed cost run counts as absent; optional: left out, the claim still evaluated
                      {"nb", {{"metric", "counter"}, {"case", "s/b"}, {"horizon_s", 1}, {"counters", {"nfe"}}, {"optional", true}}},
                      {"r", {{"metric", "ratio"}, {"of", {"nb", "n"}}, {"optional", true}}}}},
                    {"test", {{"test", ">"}, {"a", "n"}, {"b", 50}}}});
  json r = c::evaluate(claims, d);
  EXPECT_EQ(r["findings"][0]["verdict"], "not evaluated");
  EXPECT_NE(r["findings"][0]["detail"].get<std::string>().find("s/b is not in this run"), std::string::npos);
  EXPECT_EQ(r["findings"][1]["verdict"], "confirmed");
  EXPECT_EQ(r["findings"][1]["numbers"].size(), 1u) << r.dump();
  EXPECT_EQ(r["summary"], json({{"confirmed", 1}, {"not_confirmed", 0}, {"not_evaluated", 1}}));
  // no cost.csv at all
  d.rows.reset();
  r = c::evaluate(claims, d);
  EXPECT_EQ(r["findings"][1]["verdict"], "not evaluated");
  // a column that is not in the file
  json col = json::array({{{"id", 1}, {"statement", "s"}, {"test", {{"test", ">"}, {"a", {{"metric", "max"}, {"case", "s/a"}, {"column", "nope"}}}, {"b", 0}}}}});
  r = c::evaluate(col, d);
  EXPECT_EQ(r["findings"][0]["verdict"], "not evaluated");
  EXPECT_NE(r["findings"][0]["detail"].get<std::string>().find("no column nope"), std::string::npos);
}

TEST(Claims, MalformedClaimsAreRefusedWithTheirPlace) {
  auto messages = [](const json& claims) {
    std::string all;
    for (const auto& [p, m] : c::validate(claims)) all += p.to_string() + ": " + m + "\n";
    return all;
  };
  std::string m = messages(json::array({{{"id", 1}, {"statement", "s"}, {"test", {{"metric", "average"}, {"case", "a/b"}, {"column", "y"}}}}}));
  EXPECT_NE(m.find("/0/test/metric: expected a metric (range, "), std::string::npos) << m;
  m = messages(json::array({{{"id", 1}, {"statement", "s"}, {"test", {{"test", ">"}, {"a", "missing"}, {"b", 1}, {"colour", 1}}}}}));
  EXPECT_NE(m.find("/0/test/a: expected the name of one of the claim's numbers, got \"missing\""), std::string::npos) << m;
  EXPECT_NE(m.find("/0/test/colour: expected a key of > (a, b, times), got \"colour\""), std::string::npos) << m;
  m = messages(json::array({{{"id", 1}, {"statement", "s"}, {"numbers", {{"x", {{"metric", "first_time"}, {"case", "a/b"}, {"when", {{"column", "y"}, {"op", "=="}, {"value", 1}}}}}}}, {"test", true}},
                            {{"id", 1}, {"statement", "s"}, {"test", true}}}));
  EXPECT_NE(m.find("/0/numbers/x/when/op: expected one of"), std::string::npos) << m;
  EXPECT_NE(m.find("/1/id: expected an id not used before"), std::string::npos) << m;
  m = messages(json::array({{{"id", 1}, {"test", {{"metric", "max"}, {"column", "y"}}}}}));
  EXPECT_NE(m.find("/0/statement: expected a string"), std::string::npos) << m;
  EXPECT_NE(m.find("/0/test/case: expected a string, got nothing"), std::string::npos) << m;
}

}  // namespace

namespace {
// docs/claims.md lists every metric and test of the registries
TEST(Claims, TheDocsListEveryMetricAndTest) {
  std::ifstream in(std::string(TALUS_TEST_SOURCE_DIR) + "/docs/claims.md");
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_FALSE(doc.empty());
  for (const auto* reg : {&c::metrics(), &c::tests()})
    for (const c::Entry& e : *reg) {
      EXPECT_NE(doc.find("| `" + e.name + "` |"), std::string::npos) << e.name << " is not in docs/claims.md";
      for (const std::string& k : e.keys) EXPECT_NE(doc.find(k), std::string::npos) << e.name << ": key " << k;
    }
}
}  // namespace

namespace {
// experiments/experiment.schema.json offers exactly the registries' metrics and tests
TEST(Claims, TheSchemaOffersExactlyTheRegistries) {
  std::ifstream in(std::string(TALUS_TEST_SOURCE_DIR) + "/experiments/experiment.schema.json");
  const json schema = json::parse(in);
  for (const auto& [kind, reg] : {std::pair{"metric", &c::metrics()}, std::pair{"test", &c::tests()}}) {
    std::set<std::string> want, got;
    for (const c::Entry& e : *reg) want.insert(e.name);
    for (const json& n : schema["$defs"][kind]["properties"][kind]["enum"]) got.insert(n.get<std::string>());
    EXPECT_EQ(want, got) << kind;
  }
}
}  // namespace

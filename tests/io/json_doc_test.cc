// JsonDoc: strict parsing with "file:line:col" messages, and positions of values.
#include <gtest/gtest.h>

#include "tests/io/test_util.h"

namespace talus::io {
namespace {

using nlohmann::json;

std::string parse_error(const std::string& text, const std::string& file = "f.json") {
  try {
    JsonDoc::parse(text, file);
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.exit_code(), 65);
    return e.what();
  }
  return "parsed";
}

TEST(JsonDoc, ParsesAValidDocument) {
  const auto doc = JsonDoc::parse(R"({"a": [1, 2.5, "x", true, null], "b": {"c": -3}})", "ok.json");
  EXPECT_EQ(doc.root()["a"][1].get<double>(), 2.5);
  EXPECT_EQ(doc.root()["b"]["c"].get<int>(), -3);
  EXPECT_EQ(doc.file(), "ok.json");
}

TEST(JsonDoc, SyntaxErrorGivesLineAndColumn) {
  EXPECT_EQ(parse_error("{\n  \"a\": 1,\n  \"b\": tru\n}"),
            "f.json:3:8: syntax error: expected a JSON value, got 'tru' (invalid literal)");
  EXPECT_EQ(parse_error("{\"a\": 1\n \"b\": 2}"), "f.json:2:2: syntax error in object: expected '}', got string literal");
  EXPECT_EQ(parse_error("[1, 2,\n  ]"), "f.json:2:3: syntax error: expected '[', '{', or a literal, got ']'");
  EXPECT_EQ(parse_error(R"({"a": "unterminated)"),
            "f.json:1:7: syntax error: expected a JSON value, got '\"unterminated' (invalid string: missing closing quote)");
  EXPECT_EQ(parse_error(""), "f.json:1:1: syntax error: expected '[', '{', or a literal, got end of input");
}

TEST(JsonDoc, ColumnsCountCharactersNotBytes) {
  // "é" is two bytes of UTF-8 and one column
  EXPECT_EQ(parse_error("{\"é\": x}"), "f.json:1:7: syntax error: expected a JSON value, got 'x' (invalid literal)");
}

TEST(JsonDoc, RejectsTrailingGarbage) {
  EXPECT_EQ(parse_error("{\"a\": 1}\n}"), "f.json:2:1: syntax error: expected end of input, got '}'");
  EXPECT_EQ(parse_error("[1] [2]"), "f.json:1:5: syntax error: expected end of input, got '['");
  EXPECT_EQ(parse_error("{} x"), "f.json:1:4: syntax error: expected end of input, got 'x' (invalid literal)");
}

TEST(JsonDoc, RejectsDeepNestingWithoutCrashing) {
  const std::string deep = std::string(10000, '[') + std::string(10000, ']');
  EXPECT_EQ(parse_error(deep, "deep.json"),
            "deep.json:1:257: expected at most 256 nested arrays/objects, got deeper nesting");
  std::string objects;
  for (int i = 0; i < 10000; ++i) objects += "{\"a\":";
  EXPECT_EQ(parse_error(objects + "1" + std::string(10000, '}')),
            "f.json:1:1281: expected at most 256 nested arrays/objects, got deeper nesting");
  // unterminated deep input fails on depth too, not on a stack overflow
  EXPECT_NE(parse_error(std::string(100000, '[')).find("nested"), std::string::npos);
}

TEST(JsonDoc, AcceptsExactlyTheMaximumDepth) {
  const auto doc = JsonDoc::parse(std::string(256, '[') + std::string(256, ']'), "f.json");
  EXPECT_TRUE(doc.root().is_array());
  EXPECT_EQ(parse_error(std::string(257, '[') + std::string(257, ']')),
            "f.json:1:257: expected at most 256 nested arrays/objects, got deeper nesting");
}

TEST(JsonDoc, RejectsDuplicateKeys) {
  EXPECT_EQ(parse_error("{\n  \"bodies\": {\n    \"foot\": 1,\n    \"foot\": 2\n  }\n}"),
            "f.json:4:5: /bodies/foot: expected each key once per object, got duplicate key \"foot\" "
            "(first at line 3, column 13)");
  // the same key in different objects is fine
  EXPECT_NO_THROW(JsonDoc::parse(R"({"a": {"x": 1}, "b": {"x": 2}, "c": [{"x": 1}, {"x": 2}]})", "f.json"));
  // escapes are decoded before comparing: "\u0061" is "a"
  EXPECT_EQ(parse_error(R"({"a": 1, "\u0061": 2})"),
            "f.json:1:10: /a: expected each key once per object, got duplicate key \"a\" (first at line 1, column 7)");
}

TEST(JsonDoc, RejectsNonFiniteNumbers) {
  EXPECT_EQ(parse_error("{\"mass_kg\": 1e999}"), "f.json:1:13: /mass_kg: expected a finite number, got 1e999");
  EXPECT_EQ(parse_error("{\"x\": [0,\n -1e400]}"), "f.json:2:2: /x/1: expected a finite number, got -1e400");
  EXPECT_NE(parse_error("[NaN]").find("f.json:1:2: syntax error"), std::string::npos);
  EXPECT_NE(parse_error("[Infinity]").find("f.json:1:2: syntax error"), std::string::npos);
}

TEST(JsonDoc, WhereGivesPositionsOfNestedValues) {
  const std::string text =
      "{\n"
      "  \"name\": \"foot\",\n"
      "  \"bodies\": [\n"
      "    {\"mass_kg\": 1.2, \"inertia\": [1, 2, 3]},\n"
      "    {\"a/b\": {\"~t\": null}}\n"
      "  ]\n"
      "}\n";
  const auto doc = JsonDoc::parse(text, "m.json");
  using P = json::json_pointer;
  EXPECT_EQ(doc.where(P("")), "m.json:1:1: /");
  EXPECT_EQ(doc.where(P("/name")), "m.json:2:11: /name");
  EXPECT_EQ(doc.where(P("/bodies")), "m.json:3:13: /bodies");
  EXPECT_EQ(doc.where(P("/bodies/0")), "m.json:4:5: /bodies/0");
  EXPECT_EQ(doc.where(P("/bodies/0/mass_kg")), "m.json:4:17: /bodies/0/mass_kg");
  EXPECT_EQ(doc.where(P("/bodies/0/inertia/2")), "m.json:4:40: /bodies/0/inertia/2");
  EXPECT_EQ(doc.where(P("/bodies/1/a~1b/~0t")), "m.json:5:20: /bodies/1/a~1b/~0t");
  // a missing value is placed at its nearest existing parent
  EXPECT_EQ(doc.where(P("/bodies/0/length_m")), "m.json:4:5: /bodies/0/length_m");
  EXPECT_EQ(doc.where(P("/joints/0")), "m.json:1:1: /joints/0");
}

TEST(JsonDoc, LoadNamesTheFile) {
  test::ScratchDir d;
  write_file(d / "e.json", "{\"a\": [1,\n  2,,]}");
  try {
    JsonDoc::load(d / "e.json");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              (d / "e.json").string() + ":2:5: syntax error: expected '[', '{', or a literal, got ','");
  }
  EXPECT_THROW(JsonDoc::load(d / "missing.json"), MissingInputError);
}

}  // namespace
}  // namespace talus::io

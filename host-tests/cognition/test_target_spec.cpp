#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <string>

#include "vision/target_spec.h"

using namespace hakobu::vision;

namespace {

#define GOOD_SPEC \
    "{\"height_mm\":90,\"front\":\"pink\",\"back\":\"blue\",\"side\":\"yellow\"," \
    "\"tape_width_mm\":20,\"end_inset_mm\":10,\"edge_inset_mm\":5}"
const char* kGood = GOOD_SPEC;

bool parse(const std::string& s, TargetSpec* spec, SpecError* err) {
  return parseTargetSpec(s.data(), s.size(), "box.json", spec, err);
}

}  // namespace

TEST(TargetSpec, ParsesTheIssueExample) {
  TargetSpec s;
  SpecError err;
  ASSERT_TRUE(parse(kGood, &s, &err)) << err.text;
  EXPECT_FLOAT_EQ(s.height_mm, 90);
  EXPECT_STREQ(s.front, "pink");
  EXPECT_STREQ(s.back, "blue");
  EXPECT_STREQ(s.side, "yellow");
  EXPECT_FLOAT_EQ(s.tape_width_mm, 20);
  EXPECT_FLOAT_EQ(s.end_inset_mm, 10);
  EXPECT_FLOAT_EQ(s.edge_inset_mm, 5);
  EXPECT_FLOAT_EQ(s.widthFromSeparation(s.separationFromWidth(120)), 120);
  EXPECT_FLOAT_EQ(s.lengthFromLine(230), 250);
}

TEST(TargetSpec, AcceptsWhitespaceFractionsExponentsAndEscapes) {
  TargetSpec s;
  SpecError err;
  const std::string text =
      "  {\n  \"front\" : \"pi\\u006ek\",\n\t\"back\":\"blue\", \"side\":\"ye\\\"llow\",\n"
      "  \"height_mm\": 9.25e1, \"tape_width_mm\": 19.5, \"end_inset_mm\": 0,\n"
      "  \"edge_inset_mm\": 5E0 }\n";
  ASSERT_TRUE(parse(text, &s, &err)) << err.text;
  EXPECT_FLOAT_EQ(s.height_mm, 92.5f);
  EXPECT_FLOAT_EQ(s.tape_width_mm, 19.5f);
  EXPECT_STREQ(s.front, "pink");
  EXPECT_STREQ(s.side, "ye\"llow");
}

struct BadCase {
  const char* name;
  const char* text;
  const char* expect;   // substring of the error
};
// Readable test parameters (gtest prints unknown structs as raw bytes).
static void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

class TargetSpecBad : public ::testing::TestWithParam<BadCase> {};

TEST_P(TargetSpecBad, IsRefusedWithFileAndField) {
  TargetSpec s;
  SpecError err;
  EXPECT_FALSE(parse(GetParam().text, &s, &err));
  EXPECT_NE(std::strstr(err.text, "box.json"), nullptr) << err.text;
  EXPECT_NE(std::strstr(err.text, GetParam().expect), nullptr) << err.text;
}

INSTANTIATE_TEST_SUITE_P(
    Table, TargetSpecBad,
    ::testing::Values(
        BadCase{"empty", "", "expected '{'"},
        BadCase{"not_object", "[1,2]", "expected '{'"},
        BadCase{"missing", "{\"height_mm\":90}", "missing field \"front\""},
        BadCase{"unknown", "{\"height\":90}", "unknown field \"height\""},
        BadCase{"string_for_number",
                "{\"height_mm\":\"90\",\"front\":\"pink\",\"back\":\"blue\",\"side\":\"yellow\","
                "\"tape_width_mm\":20,\"end_inset_mm\":10,\"edge_inset_mm\":5}",
                "field \"height_mm\": expected a number"},
        BadCase{"number_for_string", "{\"front\":3}", "field \"front\": expected a colour name"},
        BadCase{"duplicate", "{\"front\":\"pink\",\"front\":\"blue\"}", "field \"front\" given twice"},
        BadCase{"nested", "{\"front\":{\"a\":1}}", "nested"},
        BadCase{"bool", "{\"front\":true}", "expected a number or a string"},
        BadCase{"trailing_comma", "{\"front\":\"pink\",}", "expected a field name"},
        BadCase{"trailing_text", GOOD_SPEC " x", "after the closing"},
        BadCase{"unterminated", "{\"front\":\"pink", "unterminated string"},
        BadCase{"leading_zero", "{\"height_mm\":090}", "leading zero"},
        BadCase{"bare_dot", "{\"height_mm\":9.}", "digits expected"},
        BadCase{"no_close", "{\"front\":\"pink\"", "expected ',' or '}'"},
        BadCase{"same_colour",
                "{\"height_mm\":90,\"front\":\"pink\",\"back\":\"pink\",\"side\":\"yellow\","
                "\"tape_width_mm\":20,\"end_inset_mm\":10,\"edge_inset_mm\":5}",
                "field \"back\": colour \"pink\" is already the front line"},
        BadCase{"negative",
                "{\"height_mm\":90,\"front\":\"pink\",\"back\":\"blue\",\"side\":\"yellow\","
                "\"tape_width_mm\":20,\"end_inset_mm\":-1,\"edge_inset_mm\":5}",
                "field \"end_inset_mm\": -1 is outside"},
        BadCase{"zero_height",
                "{\"height_mm\":0,\"front\":\"pink\",\"back\":\"blue\",\"side\":\"yellow\","
                "\"tape_width_mm\":20,\"end_inset_mm\":1,\"edge_inset_mm\":5}",
                "field \"height_mm\""}),
    [](const ::testing::TestParamInfo<BadCase>& i) { return std::string(i.param.name); });

TEST(TargetSpec, ReportsLineAndColumnOfASyntaxError) {
  TargetSpec s;
  SpecError err;
  EXPECT_FALSE(parse("{\n  \"front\": \"pink\",\n  \"back\" \"blue\"}", &s, &err));
  EXPECT_NE(std::strstr(err.text, "box.json:3:10"), nullptr) << err.text;
}

TEST(TargetSpec, RolesComeFromNamesNotIndexOrder) {
  TargetSpec s;
  SpecError err;
  ASSERT_TRUE(parse(kGood, &s, &err));
  // default.col order: pink is 5, blue 6, yellow 3.
  const char* names[] = {"unclassified", "unsaturated", "green", "yellow", "orange", "pink", "blue"};
  RoleTable t;
  ASSERT_TRUE(bindRoles(s, names, 7, "default.col", &t, &err)) << err.text;
  EXPECT_EQ(t.of(5), LineRole::kFront);
  EXPECT_EQ(t.of(6), LineRole::kBack);
  EXPECT_EQ(t.of(3), LineRole::kSide);
  EXPECT_EQ(t.of(2), LineRole::kNone);
  EXPECT_EQ(t.colour[0], 5);
  // The same spec against a .col that lists the colours in another order.
  const char* other[] = {"blue", "yellow", "pink"};
  ASSERT_TRUE(bindRoles(s, other, 3, "other.col", &t, &err));
  EXPECT_EQ(t.of(2), LineRole::kFront);
  EXPECT_EQ(t.of(0), LineRole::kBack);
  const char* missing[] = {"green", "pink", "blue"};
  EXPECT_FALSE(bindRoles(s, missing, 3, "x.col", &t, &err));
  EXPECT_NE(std::strstr(err.text, "\"side\": colour \"yellow\" is not a class in x.col"), nullptr)
      << err.text;
}

TEST(TargetSpec, LoadsAFileAndNamesItInErrors) {
  const std::string path = ::testing::TempDir() + "hakobu_spec_test.json";
  FILE* f = std::fopen(path.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  std::fputs(kGood, f);
  std::fclose(f);
  TargetSpec s;
  SpecError err;
  ASSERT_TRUE(loadTargetSpec(path.c_str(), &s, &err)) << err.text;
  EXPECT_STREQ(s.side, "yellow");
  f = std::fopen(path.c_str(), "wb");
  std::fputs("{\"height_mm\":90,", f);
  std::fclose(f);
  EXPECT_FALSE(loadTargetSpec(path.c_str(), &s, &err));
  EXPECT_NE(std::strstr(err.text, path.c_str()), nullptr) << err.text;
  std::remove(path.c_str());
  EXPECT_FALSE(loadTargetSpec("/nonexistent/box.json", &s, &err));
  EXPECT_NE(std::strstr(err.text, "/nonexistent/box.json: cannot open"), nullptr) << err.text;
}

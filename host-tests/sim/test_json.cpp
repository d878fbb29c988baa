#include <gtest/gtest.h>

#include "tools/sim/json.h"

using hakobu::sim::Json;
using hakobu::sim::JsonError;

TEST(Json, ParsesNestedValues) {
  Json j = Json::parse(R"({"a": 1.5, "b": [true, null, "x\n"], "c": {"d": -2e3}})");
  EXPECT_DOUBLE_EQ(j["a"].number(), 1.5);
  EXPECT_TRUE(j["b"].array()[0].boolean());
  EXPECT_TRUE(j["b"].array()[1].isNull());
  EXPECT_EQ(j["b"].array()[2].string(), "x\n");
  EXPECT_DOUBLE_EQ(j["c"]["d"].number(), -2000.0);
  EXPECT_DOUBLE_EQ(j.get("missing", 7.0), 7.0);
}

TEST(Json, ErrorsNameLineAndColumn) {
  try {
    Json::parse("{\n  \"a\": 1,\n  \"b\" 2\n}", "s.json");
    FAIL() << "no error";
  } catch (const JsonError& e) {
    EXPECT_NE(std::string(e.what()).find("s.json:3:"), std::string::npos) << e.what();
  }
}

TEST(Json, ErrorsNameTheFieldPath) {
  Json j = Json::parse(R"({"box": {"size": [1, "two"]}})", "s.json");
  try {
    j["box"]["size"].array()[1].number();
    FAIL() << "no error";
  } catch (const JsonError& e) {
    EXPECT_NE(std::string(e.what()).find("box.size[1]"), std::string::npos) << e.what();
  }
  EXPECT_THROW(j["box"].checkKeys({"sizes"}), JsonError);
  EXPECT_THROW(Json::parse(R"({"a":1,"a":2})"), JsonError);
  EXPECT_THROW(Json::parse("[1,2"), JsonError);
}

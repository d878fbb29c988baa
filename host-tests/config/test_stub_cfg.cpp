#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "hal/config/stub_cfg.h"

using namespace hakobu::config;

namespace {
struct Parsed {
  std::unique_ptr<StubCfg> cfg = std::make_unique<StubCfg>();
  Errors errors;
  bool ok = false;
  std::string all() const {
    std::string s;
    char buf[512];
    for (std::size_t i = 0; i < errors.count(); ++i) s += std::string(errors.format(i, buf, sizeof buf)) + "\n";
    return s;
  }
};
Parsed parse(const std::string& text) {
  Parsed p;
  p.ok = parseStubCfg(text.data(), text.size(), "stub.cfg", p.cfg.get(), &p.errors);
  return p;
}
const char* kGood =
    "//\n"
    "// The vision object.\n"
    "//\n"
    "ObjectName : Vision\n"
    "NumOfOSubject   : 1\n"
    "NumOfOObserver  : 2\n"
    "Service : \"Vision.Lines.LineSet.S\", null, ReadyLines()\n"
    "Service : \"Vision.Image.OFbkImageVectorData.O\", Connect(), NotifyImage()   // frames\n"
    "Service : \"Vision.Sensor.OSensorFrameVectorData.O\", null, NotifySensor()\n";
}  // namespace

TEST(StubCfg, ParsesTheSdkLayout) {
  Parsed p = parse(kGood);
  ASSERT_TRUE(p.ok) << p.all();
  EXPECT_STREQ(p.cfg->object_name, "Vision");
  EXPECT_EQ(p.cfg->num_subjects, 1u);
  EXPECT_EQ(p.cfg->num_observers, 2u);
  ASSERT_EQ(p.cfg->count, 3u);
  const Service& lines = p.cfg->services[0];
  EXPECT_EQ(lines.port.direction, PortRef::kSubject);
  EXPECT_STREQ(lines.port.port, "Lines");
  EXPECT_STREQ(lines.connect_fn, "");
  EXPECT_STREQ(lines.handler_fn, "ReadyLines");
  EXPECT_EQ(lines.line, 7u);
  const Service* image = p.cfg->find("Image", PortRef::kObserver);
  ASSERT_NE(image, nullptr);
  EXPECT_STREQ(image->connect_fn, "Connect");
  EXPECT_STREQ(image->handler_fn, "NotifyImage");
  EXPECT_STREQ(image->port.data, "OFbkImageVectorData");
  EXPECT_STREQ(p.cfg->find("Sensor", PortRef::kObserver)->handler_fn, "NotifySensor");
  EXPECT_EQ(p.cfg->find("Image", PortRef::kSubject), nullptr);
}

struct Case {
  const char* from;   // replaced in kGood ...
  const char* to;     // ... by this
  const char* expected;   // one error, exactly
};
// Readable test parameters (gtest prints unknown structs as raw bytes).
static void PrintTo(const Case& c, std::ostream* os) { *os << ::testing::PrintToString(c.from) << " -> " << ::testing::PrintToString(c.to); }
class StubCfgBad : public ::testing::TestWithParam<Case> {};

TEST_P(StubCfgBad, GivesOneErrorWithFileAndLine) {
  std::string text = kGood;
  std::size_t at = text.find(GetParam().from);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, std::string(GetParam().from).size(), GetParam().to);
  Parsed p = parse(text);
  EXPECT_FALSE(p.ok);
  EXPECT_EQ(p.all(), std::string(GetParam().expected) + "\n");
}

INSTANTIATE_TEST_SUITE_P(
    Table, StubCfgBad,
    ::testing::Values(
        Case{"ObjectName : Vision\n", "", "stub.cfg:0: ObjectName is missing"},
        Case{"NumOfOSubject   : 1", "NumOfOSubject : 2",
             "stub.cfg:5: NumOfOSubject is 2 but 1 subject services are listed"},
        Case{"NumOfOObserver  : 2", "NumOfOObserver : two",
             "stub.cfg:6: NumOfOObserver must be a count (0-9999), not 'two'\nstub.cfg:0: NumOfOObserver is missing"},
        Case{"ReadyLines()", "ReadyLines",
             "stub.cfg:7: ready function must be 'null' or 'Name()', not 'ReadyLines'"},
        Case{"NotifyImage()", "null", "stub.cfg:8: observer Vision.Image needs a notify function, not null"},
        Case{"\"Vision.Lines.LineSet.S\"", "\"Cognition.Lines.LineSet.S\"",
             "stub.cfg:7: service of object 'Cognition' in the stub of 'Vision'"},
        Case{"\"Vision.Lines.LineSet.S\"", "\"Vision.Lines.LineSet\"",
             "stub.cfg:7: service 'Vision.Lines.LineSet' must be Object.Port.Data.S|O (4 dot-separated parts)"},
        Case{"\"Vision.Lines.LineSet.S\", null,", "\"Vision.Lines.LineSet.S\" null",
             "stub.cfg:7: Service needs '\"port\", connect function, handler function'"},
        Case{"\"Vision.Lines.LineSet.S\"", "\"Vision.Lines.LineSet.S",
             "stub.cfg:7: Service port name has no closing quote"},
        Case{"Sensor.OSensorFrameVectorData.O", "Image.OSensorFrameVectorData.O",
             "stub.cfg:9: port Image.O already declared on line 8"},
        Case{"ObjectName : Vision\n", "ObjectName : Vision\nObjectName : Other\n",
             "stub.cfg:5: ObjectName given again (first on line 4)"},
        Case{"ObjectName : Vision\n", "ObjectName : Vision\nStackSize : 8192\n",
             "stub.cfg:5: unknown key 'StackSize' (ObjectName, NumOfOSubject, NumOfOObserver, Service)"},
        Case{"ObjectName : Vision\n", "ObjectName : Vision\nnonsense\n",
             "stub.cfg:5: expected 'Key : value', found 'nonsense'"}));

#include <gtest/gtest.h>

#include <cstring>
#include <set>
#include <string>

#include "firmware/msg/all.h"

using namespace hakobu::msg;

TEST(Messages, TableHasUniqueNamesAndRecordIds) {
  std::set<std::string> names;
  std::set<unsigned> ids;
  for (const MessageInfo& m : kMessages) {
    EXPECT_TRUE(names.insert(m.name).second) << m.name;
    EXPECT_TRUE(ids.insert(m.record_id).second) << m.name;
    EXPECT_GT(m.size, 0u);
    EXPECT_GE(m.version, 1u);
  }
  EXPECT_EQ(kNumMessages, 11u);
}

TEST(Messages, FindByDataName) {
  const MessageInfo* m = findMessage("LineSet");
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->size, sizeof(LineSet));
  EXPECT_EQ(m->record_id, RecordId<LineSet>::kValue);
  EXPECT_EQ(findMessage("LineSe"), nullptr);
  EXPECT_EQ(findMessage("LineSetX"), nullptr);
}

TEST(Messages, RobotCommMessagesCarryOpenRDataNames) {
  EXPECT_STREQ(MessageTraits<CameraFrame>::kName, "OFbkImageVectorData");
  EXPECT_STREQ(MessageTraits<SensorFrame>::kName, "OSensorFrameVectorData");
  EXPECT_STREQ(MessageTraits<EffectorCommand>::kName, "OCommandVectorData");
  EXPECT_NE(findMessage("OFbkImageVectorData"), nullptr);
}

TEST(Messages, CameraFrameBandAddressing) {
  static CameraFrame f;
  std::memset(&f, 0, sizeof f);
  f.band(hakobu::ers7::kBandCb, 3)[7] = 42;
  EXPECT_EQ(f.data[3 * 1248 + 2 * 208 + 7], 42);
  EXPECT_EQ(sizeof(f.data), 199680u);
}

TEST(Messages, SetTextTruncatesAndTerminates) {
  PilotEvent e{};
  setText(e.text, "a very long reason text that will not fit into the forty-eight bytes");
  EXPECT_EQ(e.text[sizeof e.text - 1], '\0');
  EXPECT_EQ(std::strlen(e.text), sizeof e.text - 1);
}

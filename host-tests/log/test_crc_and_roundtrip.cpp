#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "firmware/log/crc32.h"
#include "firmware/log/format.h"
#include "firmware/log/reader.h"
#include "firmware/log/records.h"
#include "firmware/log/writer.h"
#include "host-tests/log/log_builder.h"

using namespace hakobu;

TEST(Crc32, KnownValues) {
  EXPECT_EQ(log::crc32("123456789", 9), 0xCBF43926u);
  EXPECT_EQ(log::crc32("", 0), 0u);
  EXPECT_EQ(log::crc32("The quick brown fox jumps over the lazy dog", 43), 0x414FA339u);
  log::Crc32 c;   // in pieces gives the same
  c.update("1234", 4);
  c.update("56789", 5);
  EXPECT_EQ(c.value(), 0xCBF43926u);
}

TEST(RecordTypes, AreGeneratedFromTheMessageListPlusLogKinds) {
  ASSERT_EQ(log::numRecordTypes(), msg::kNumMessages + 2);
  for (std::size_t i = 0; i < msg::kNumMessages; ++i) {
    const log::RecordType* t = log::findRecordType(msg::kMessages[i].record_id);
    ASSERT_NE(t, nullptr);
    EXPECT_STREQ(t->name, msg::kMessages[i].name);
    EXPECT_EQ(t->size, msg::kMessages[i].size);
    EXPECT_EQ(t->version, msg::kMessages[i].version);
  }
  EXPECT_STREQ(log::findRecordType(100)->name, "GroundTruth");
  EXPECT_STREQ(log::findRecordType(log::kTextRecordId)->name, "Text");
  EXPECT_EQ(log::recordIdOf("LineSet"), 4u);
  EXPECT_EQ(log::recordIdOf("OFbkImageVectorData"), 1u);
}

namespace {

// Fills a message with a pattern that depends on its type.
template <class T>
std::unique_ptr<T> patterned(int salt) {
  auto m = std::make_unique<T>();
  auto* b = reinterpret_cast<unsigned char*>(m.get());
  for (std::size_t i = 0; i < sizeof(T); ++i) b[i] = static_cast<unsigned char>(i * 7 + salt);
  return m;
}

template <class T>
void writeOne(log::LogWriter& w, int salt) {
  EXPECT_TRUE(w.write(static_cast<std::uint64_t>(salt) * 1000, *patterned<T>(salt)));
}

template <class T>
void expectOne(log::LogReader& r, int salt) {
  log::Record rec;
  log::LogError err;
  ASSERT_EQ(r.next(&rec, &err), log::LogReader::Next::kRecord) << msg::MessageTraits<T>::kName;
  EXPECT_EQ(rec.timestamp_us, static_cast<std::uint64_t>(salt) * 1000);
  auto got = std::make_unique<T>();
  ASSERT_TRUE(log::decode(rec, got.get())) << msg::MessageTraits<T>::kName;
  EXPECT_EQ(std::memcmp(got.get(), patterned<T>(salt).get(), sizeof(T)), 0) << msg::MessageTraits<T>::kName;
  EXPECT_STREQ(rec.info->name, msg::MessageTraits<T>::kName);
}

}  // namespace

TEST(LogRoundTrip, EveryMessageTypeAndTheLogKinds) {
  test::VectorSink sink;
  log::LogWriter w(sink);
  ASSERT_TRUE(w.begin());
  int salt = 0;
#define HAKOBU_MSG(T, ID) writeOne<msg::T>(w, ++salt);
#include "firmware/msg/messages.def"
#undef HAKOBU_MSG
  writeOne<msg::GroundTruth>(w, ++salt);
  ASSERT_TRUE(w.writeText(77, "box seen at 1.2 m"));
  ASSERT_TRUE(w.writeText(78, ""));
  EXPECT_EQ(w.records(), msg::kNumMessages + 3);
  EXPECT_EQ(w.bytes(), sink.bytes.size());

  log::LogReader r(sink.bytes.data(), sink.bytes.size());
  ASSERT_TRUE(r.headerValid());
  EXPECT_EQ(r.formatVersion(), 1u);
  EXPECT_EQ(r.numTypes(), log::numRecordTypes());
  salt = 0;
#define HAKOBU_MSG(T, ID) expectOne<msg::T>(r, ++salt);
#include "firmware/msg/messages.def"
#undef HAKOBU_MSG
  expectOne<msg::GroundTruth>(r, ++salt);
  log::Record rec;
  log::LogError err;
  ASSERT_EQ(r.next(&rec, &err), log::LogReader::Next::kRecord);
  EXPECT_EQ(rec.type, log::kTextRecordId);
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(rec.payload), rec.size), "box seen at 1.2 m");
  ASSERT_EQ(r.next(&rec, &err), log::LogReader::Next::kRecord);
  EXPECT_EQ(rec.size, 0u);
  EXPECT_EQ(r.next(&rec, &err), log::LogReader::Next::kEnd);
}

TEST(LogWriter, RefusesWrongUseAndAFullSink) {
  std::uint8_t buf[2048];
  log::BufferSink sink(buf, sizeof buf);
  log::LogWriter w(sink);
  msg::Odometry o{};
  EXPECT_FALSE(w.write(1, o));                      // before begin()
  ASSERT_TRUE(w.begin());
  EXPECT_FALSE(w.begin());                          // twice
  EXPECT_FALSE(w.writeRecord(999, 1, &o, sizeof o));   // unknown type
  EXPECT_FALSE(w.writeRecord(msg::RecordId<msg::Odometry>::kValue, 1, &o, sizeof o - 1));   // wrong size
  EXPECT_TRUE(w.ok());
  int written = 0;
  while (w.write(1, o)) ++written;
  EXPECT_TRUE(sink.overflowed());
  EXPECT_FALSE(w.ok());
  EXPECT_EQ(w.records(), static_cast<std::uint64_t>(written));
  // What did fit reads back: the records written, then the cut one.
  log::LogReader r(buf, sink.size());
  log::Record rec;
  log::LogError err;
  int read = 0;
  log::LogReader::Next n;
  while ((n = r.next(&rec, &err)) == log::LogReader::Next::kRecord) ++read;
  EXPECT_EQ(read, written);
}

TEST(LogWriter, LongTextIsCut) {
  test::VectorSink sink;
  log::LogWriter w(sink);
  w.begin();
  std::string big(3000, 'x');
  ASSERT_TRUE(w.writeText(5, big.c_str()));
  log::LogReader r(sink.bytes.data(), sink.bytes.size());
  log::Record rec;
  log::LogError err;
  ASSERT_EQ(r.next(&rec, &err), log::LogReader::Next::kRecord);
  EXPECT_EQ(rec.size, log::kMaxTextBytes);
}

TEST(LogFormat, HeaderLayoutIsAsDocumented) {
  std::vector<std::uint8_t> b = test::smallLog(0);
  ASSERT_EQ(b.size(), log::fileHeaderBytes(log::numRecordTypes()));
  EXPECT_EQ(std::memcmp(b.data(), "HKBLOG\r\n", 8), 0);
  EXPECT_EQ(log::get16(b.data() + 8), 1u);
  EXPECT_EQ(log::get16(b.data() + 10), log::numRecordTypes());
  EXPECT_EQ(log::get32(b.data() + 12), b.size());
  EXPECT_EQ(log::get16(b.data() + 16), 1u);   // the first type: CameraFrame, id 1
  EXPECT_STREQ(reinterpret_cast<const char*>(b.data() + 16 + 12), "OFbkImageVectorData");
  EXPECT_EQ(log::crc32(b.data(), b.size() - 4), log::get32(b.data() + b.size() - 4));
}

#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "firmware/log/format.h"
#include "firmware/log/reader.h"
#include "firmware/log/summary.h"
#include "host-tests/log/log_builder.h"

using namespace hakobu;

namespace {

struct Item {
  bool error;
  std::size_t offset;
  std::size_t skipped;       // errors
  log::Problem problem;      // errors
  std::uint64_t timestamp;   // records
};

std::vector<Item> readAll(const std::vector<std::uint8_t>& b) {
  log::LogReader r(b.data(), b.size());
  std::vector<Item> items;
  log::Record rec;
  log::LogError err;
  for (;;) {
    auto n = r.next(&rec, &err);
    if (n == log::LogReader::Next::kEnd) break;
    if (n == log::LogReader::Next::kError)
      items.push_back({true, err.offset, err.skipped, err.problem, 0});
    else
      items.push_back({false, rec.offset, 0, log::Problem::kGarbage, rec.timestamp_us});
    EXPECT_LT(items.size(), b.size() + 2) << "the reader must make progress";
    if (items.size() > b.size() + 2) break;
  }
  return items;
}

std::vector<std::uint64_t> goodTimes(const std::vector<Item>& items) {
  std::vector<std::uint64_t> t;
  for (const Item& i : items)
    if (!i.error) t.push_back(i.timestamp);
  return t;
}

log::LogSummary summary(const std::vector<std::uint8_t>& b) {
  log::LogSummary s;
  log::summarize(b.data(), b.size(), &s);
  return s;
}

}  // namespace

TEST(LogDamage, FlippedBytesTruncatedTailAndGarbageBetweenRecords) {
  // GIVEN a log of 10 records
  std::vector<std::size_t> at;
  std::vector<std::uint8_t> b = test::smallLog(10, &at);
  const std::size_t end = b.size();
  // WHEN record 2 (timestamp 3000) has a flipped payload byte, ...
  b[at[2] + log::kRecordHeaderBytes + 3] ^= 0x10;
  // ... record 6's timestamp has a flipped bit (caught by the CRC too), ...
  b[at[6] + 9] ^= 0x01;
  // ... 36 bytes of garbage sit between records 4 and 5, ...
  const std::string junk = "this is not a record, but \xB7HK nearly";
  b.insert(b.begin() + static_cast<std::ptrdiff_t>(at[5]), junk.begin(), junk.end());
  // ... and the tail is cut 5 bytes into record 9's payload
  b.resize(end + junk.size() - (end - at[9]) + log::kRecordHeaderBytes + 5);

  // THEN every good record is recovered, in order ...
  std::vector<Item> items = readAll(b);
  EXPECT_EQ(goodTimes(items), (std::vector<std::uint64_t>{1000, 2000, 4000, 5000, 6000, 8000, 9000}));
  // ... and every bad one is reported with its offset and reason
  std::vector<Item> errors;
  for (const Item& i : items)
    if (i.error) errors.push_back(i);
  ASSERT_EQ(errors.size(), 4u);
  EXPECT_EQ(errors[0].offset, at[2]);
  EXPECT_EQ(errors[0].problem, log::Problem::kBadCrc);
  EXPECT_EQ(errors[0].skipped, at[3] - at[2]);
  EXPECT_EQ(errors[1].offset, at[5]);
  EXPECT_EQ(errors[1].problem, log::Problem::kGarbage);
  EXPECT_EQ(errors[1].skipped, junk.size());
  EXPECT_EQ(errors[2].offset, at[6] + junk.size());
  EXPECT_EQ(errors[2].problem, log::Problem::kBadCrc);
  EXPECT_EQ(errors[3].offset, at[9] + junk.size());
  EXPECT_EQ(errors[3].problem, log::Problem::kTruncated);
  EXPECT_EQ(errors[3].offset + errors[3].skipped, b.size());

  log::LogSummary s = summary(b);
  EXPECT_TRUE(s.tiles);
  EXPECT_EQ(s.records, 7u);
  EXPECT_EQ(s.errors, 4u);
  EXPECT_EQ(s.first_us, 1000u);
  EXPECT_EQ(s.last_us, 9000u);
}

TEST(LogDamage, EverySingleByteFlipLosesOnlyTheRecordItHits) {
  std::vector<std::size_t> at;
  const std::vector<std::uint8_t> clean = test::smallLog(6, &at);
  at.push_back(clean.size());
  for (std::size_t p = 0; p < clean.size(); ++p) {
    std::vector<std::uint8_t> b = clean;
    b[p] ^= 0x5A;
    log::LogSummary s = summary(b);
    ASSERT_TRUE(s.tiles) << "flip at " << p;
    if (p < at[0]) {
      // In the header: reported, then every record is still found by scanning.
      EXPECT_FALSE(s.header_valid) << p;
      EXPECT_EQ(s.records, 6u) << p;
    } else {
      EXPECT_TRUE(s.header_valid);
      EXPECT_EQ(s.records, 5u) << "flip at " << p;
      EXPECT_EQ(s.errors, 1u) << "flip at " << p;
      std::size_t hit = 0;
      while (at[hit + 1] <= p) ++hit;
      EXPECT_EQ(s.error_list[0].offset, at[hit]) << "flip at " << p;
    }
  }
}

TEST(LogDamage, CutAtEveryLength) {
  std::vector<std::size_t> at;
  const std::vector<std::uint8_t> clean = test::smallLog(4, &at);
  at.push_back(clean.size());
  for (std::size_t len = 0; len <= clean.size(); ++len) {
    std::vector<std::uint8_t> b(clean.begin(), clean.begin() + static_cast<std::ptrdiff_t>(len));
    log::LogSummary s = summary(b);
    ASSERT_TRUE(s.tiles) << len;
    std::uint64_t whole = 0;
    while (whole < 4 && at[whole + 1] <= len) ++whole;
    if (len >= at[0]) {
      EXPECT_EQ(s.records, whole) << len;
      bool cut_inside = len != at[whole];
      EXPECT_EQ(s.errors, cut_inside ? 1u : 0u) << len;
      if (cut_inside) {
        EXPECT_EQ(s.error_list[0].problem, log::Problem::kTruncated) << len;
      }
    } else {
      EXPECT_FALSE(s.header_valid) << len;
      EXPECT_EQ(s.records, 0u) << len;
    }
  }
}

TEST(LogDamage, EmptyAndNullBuffers) {
  log::LogReader r(nullptr, 100);
  log::Record rec;
  log::LogError err;
  ASSERT_EQ(r.next(&rec, &err), log::LogReader::Next::kError);
  EXPECT_EQ(err.problem, log::Problem::kBadHeader);
  EXPECT_EQ(r.next(&rec, &err), log::LogReader::Next::kEnd);
  std::vector<std::uint8_t> empty;
  log::LogSummary s = summary(empty);
  EXPECT_TRUE(s.tiles);
  EXPECT_EQ(s.errors, 1u);
}

TEST(LogDamage, AForgedRecordWithAWrongSizeIsRefused) {
  // A record header claiming Odometry with a huge size and a matching
  // marker must not make the reader read past the end.
  std::vector<std::uint8_t> b = test::smallLog(1);
  std::uint8_t h[log::kRecordHeaderBytes] = {0xB7, 'H', 'K', 'R'};
  log::put16(h + 4, 9);
  log::put32(h + 16, 0xFFFFFFF0u);
  b.insert(b.end(), h, h + sizeof h);
  log::LogSummary s = summary(b);
  EXPECT_TRUE(s.tiles);
  EXPECT_EQ(s.records, 1u);
  ASSERT_EQ(s.errors, 1u);
  EXPECT_EQ(s.error_list[0].problem, log::Problem::kBadSize);
}

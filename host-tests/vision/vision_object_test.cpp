// The Vision object: ports as the object plan and stub.cfg say; LineSets
// with the joint angles at exposure interpolated from the sensor frames,
// per-stage costs, the lines of the frame; no allocation per frame.
#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <vector>

#include "firmware/vision/VisionObject.h"
#include "hal/config/stub_cfg.h"
#include "host-tests/vision/alloc_count.h"
#include "host-tests/vision/render.h"

using namespace hakobu;
using vision::VisionObject;

namespace {

struct Capture : hal::Transport {
  std::vector<msg::LineSet>* got;   // reserved before frames flow
  bool publish(hal::Port&, const void* d, std::size_t n) override {
    if (n != sizeof(msg::LineSet)) return false;
    if (got->size() < got->capacity()) {
      got->emplace_back();
      std::memcpy(&got->back(), d, n);
    }
    return true;
  }
  void assertReady(hal::Port&) override {}
};

hal::ObserverBase& observer(VisionObject& o, const char* name) {
  return *static_cast<hal::ObserverBase*>(o.findPort(name, hal::Port::Kind::kObserver));
}

std::uint32_t g_ticks = 0;
std::uint32_t fakeMeter(void*) { return g_ticks += 1000; }

msg::SensorFrame sensorFrame(std::uint64_t t0, std::int32_t base) {
  msg::SensorFrame s;
  std::memset(&s, 0, sizeof s);
  s.timestamp_us = t0;
  s.num_frames = 4;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < ers7::kNumJoints; ++j)
      s.joint_urad[i][j] = base + static_cast<std::int32_t>((t0 + 8000u * i) / 8) * (j + 1) - 100000 * j;
  return s;
}

}  // namespace

TEST(VisionObject, PortsMatchPlanAndStubCfg) {
  auto o = std::make_unique<VisionObject>();
  EXPECT_STREQ(o->name(), "Vision");
  struct Want {
    const char* name;
    const char* type;
    hal::Port::Kind kind;
  } want[] = {{"Lines", "LineSet", hal::Port::Kind::kSubject},
              {"Image", "OFbkImageVectorData", hal::Port::Kind::kObserver},
              {"Sensor", "OSensorFrameVectorData", hal::Port::Kind::kObserver}};
  config::StubCfg stub;
  config::Errors errors;
  ASSERT_TRUE(config::loadStubCfg(HAKOBU_SOURCE_DIR "/firmware/vision/stub.cfg", &stub, &errors));
  EXPECT_STREQ(stub.object_name, "Vision");
  ASSERT_EQ(o->numPorts(), 3u);
  ASSERT_EQ(stub.count, 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_STREQ(o->port(i).name(), want[i].name);
    EXPECT_STREQ(o->port(i).type(), want[i].type);
    EXPECT_EQ(o->port(i).kind(), want[i].kind);
    EXPECT_STREQ(stub.services[i].port.port, want[i].name);
    EXPECT_STREQ(stub.services[i].port.data, want[i].type);
  }
  EXPECT_EQ(observer(*o, "Image").overflow(), hal::Overflow::kNewestWins);
  EXPECT_EQ(observer(*o, "Sensor").overflow(), hal::Overflow::kNewestWins);
}

TEST(VisionObject, LinesWithJointsAtExposureAndCosts) {
  auto o = std::make_unique<VisionObject>();
  auto table = std::make_unique<vision::ColorTable>();
  vtest::makeSyntheticTable(*table);
  o->setColorTable(table.get());
  o->config().lines.color_mask = vtest::kTapeMask;
  o->setCostMeter(fakeMeter, nullptr);
  std::vector<msg::LineSet> got;
  got.reserve(16);
  Capture cap;
  cap.got = &got;
  static_cast<hal::SubjectBase*>(o->findPort("Lines", hal::Port::Kind::kSubject))->bind(&cap);
  hal::Context ctx;
  o->doInit(ctx);
  o->doStart();

  auto frame = std::make_unique<msg::CameraFrame>();
  std::memset(frame.get(), 0, sizeof *frame);
  vtest::render(vtest::boxScene(104, 80, 1.2, 0.3), 8, 3, frame->data);

  // Before any sensor frame: zero angles, counted.
  frame->frame_number = 7;
  frame->timestamp_us = 1000000;
  observer(*o, "Image").deliver(frame.get());
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(o->counters().exposure_without_sensor, 1u);
  EXPECT_EQ(got[0].num_segments, 3u);
  EXPECT_EQ(got[0].frame_number, 7u);

  // Sensor frames 960..1088 ms, every 8 ms.
  for (std::uint64_t t = 960000; t < 1090000; t += 32000) {
    const msg::SensorFrame s = sensorFrame(t, 5000);
    observer(*o, "Sensor").deliver(&s);
  }
  EXPECT_EQ(o->counters().sensor_frames, 20u);
  // Exposure 3 ms after the 1000 ms motion frame: 3/8 of the way to the next.
  frame->frame_number = 8;
  frame->timestamp_us = 1003000;
  const long allocs = vtest::allocationCount();
  observer(*o, "Image").deliver(frame.get());
  EXPECT_EQ(vtest::allocationCount() - allocs, 0) << "allocation per frame";
  ASSERT_EQ(got.size(), 2u);
  const msg::LineSet& l = got[1];
  EXPECT_EQ(l.timestamp_us, 1003000u);
  for (int j = 0; j < ers7::kNumJoints; ++j) {
    // Joint j is linear in time: base + t/8 * (j+1) - 100000 j, exact at 1003000.
    const std::int32_t want = 5000 + static_cast<std::int32_t>(1003000 / 8) * (j + 1) - 100000 * j;
    const std::int32_t have = j < 3 ? l.head_urad[j] : l.leg_urad[j - 3];
    EXPECT_EQ(have, want) << "joint " << j;
  }
  EXPECT_EQ(o->counters().exposure_extrapolated, 0u);
  EXPECT_EQ(l.cost_lookup, 1000u);
  EXPECT_EQ(l.cost_runs, 1000u);
  EXPECT_EQ(l.cost_regions, 1000u);
  EXPECT_EQ(l.cost_lines, 1000u);
  ASSERT_EQ(l.num_segments, 3u);
  int colours = 0;
  for (std::uint32_t i = 0; i < l.num_segments; ++i) {
    colours |= 1 << l.segments[i].color;
    EXPECT_LE(l.segments[i].x1_q8, l.segments[i].x2_q8);
  }
  EXPECT_EQ(colours, (1 << vtest::kPink) | (1 << vtest::kBlue) | (1 << vtest::kOrange));
  EXPECT_EQ(std::memcmp(&l, &o->lastLineSet(), sizeof l), 0);

  // Exposure after the newest motion frame: nearest used, counted.
  frame->timestamp_us = 2000000;
  observer(*o, "Image").deliver(frame.get());
  EXPECT_EQ(o->counters().exposure_extrapolated, 1u);
  const std::int32_t newest = 5000 + static_cast<std::int32_t>((1088000 + 24000) / 8);
  EXPECT_EQ(got.back().head_urad[0], newest);

  // Out-of-order sensor frames are ignored and counted.
  const msg::SensorFrame old = sensorFrame(900000, 0);
  observer(*o, "Sensor").deliver(&old);
  EXPECT_EQ(o->counters().sensor_out_of_order, 4u);
}

TEST(VisionObject, NoTableNoLines) {
  auto o = std::make_unique<VisionObject>();
  auto frame = std::make_unique<msg::CameraFrame>();
  std::memset(frame.get(), 0, sizeof *frame);
  observer(*o, "Image").deliver(frame.get());
  EXPECT_EQ(o->counters().frames_without_table, 1u);
  EXPECT_EQ(o->counters().frames, 0u);
  vision::LoadError e;
  EXPECT_FALSE(o->loadColorTable("/nonexistent.tm", "/nonexistent.col", e));
  EXPECT_NE(std::strstr(e.text, "/nonexistent.tm: cannot open"), nullptr);
}

TEST(VisionObject, FillSegmentsKeepsTheLargest) {
  auto b = std::make_unique<vision::LineBuffers>();
  b->num_lines = 40;
  for (std::uint32_t i = 0; i < 40; ++i) {
    std::memset(&b->lines[i], 0, sizeof b->lines[i]);
    b->lines[i].pixels = (i * 7) % 40 + 10;   // 10..49, each once
    b->lines[i].color = static_cast<std::uint8_t>(i % 7);
    b->lines[i].flags = vision::Line::kValid2;
  }
  msg::LineSet out;
  EXPECT_EQ(vision::fillSegments(*b, out), 8u);
  ASSERT_EQ(out.num_segments, 32u);
  for (std::uint32_t i = 0; i < 32; ++i) {
    EXPECT_GE(out.segments[i].pixels, 18u);
    EXPECT_EQ(out.segments[i].flags, msg::LineSegment::kValid2);
  }
}

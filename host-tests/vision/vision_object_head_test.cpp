// The Vision object with a moving head: each LineSet carries the head
// angles at its camera exposure, not the newest sensor sample's.  Events in
// the simulator's (and the robot's) order: a motion frame every 8 ms, a
// sensor message of the last four every 32 ms, a camera frame every
// 33.367 ms stamped with its exposure, so most exposures are newer than the
// newest joint sample when the image arrives.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

#include "firmware/vision/VisionObject.h"
#include "host-tests/vision/alloc_count.h"
#include "host-tests/vision/render.h"

using namespace hakobu;
using vision::VisionObject;

namespace {

std::uint64_t g_now_us = 0;   // the event being delivered

struct Published {
  msg::LineSet lines;
  std::uint64_t at_us;
};

struct Capture : hal::Transport {
  std::vector<Published>* got;   // reserved before frames flow
  bool publish(hal::Port&, const void* d, std::size_t n) override {
    if (n != sizeof(msg::LineSet)) return false;
    if (got->size() < got->capacity()) {
      got->emplace_back();
      std::memcpy(&got->back().lines, d, n);
      got->back().at_us = g_now_us;
    }
    return true;
  }
  void assertReady(hal::Port&) override {}
};

hal::ObserverBase& observer(VisionObject& o, const char* name) {
  return *static_cast<hal::ObserverBase*>(o.findPort(name, hal::Port::Kind::kObserver));
}

// The head scans: tilt, pan and nod as sines (up to 3.1 rad/s), in urad.
double headRad(int j, std::uint64_t t_us) {
  const double t = static_cast<double>(t_us) * 1e-6;
  const double amp[3] = {0.5, 0.8, 0.3}, period[3] = {1.0, 1.7, 0.8};
  return amp[j] * std::sin(6.283185307179586 * t / period[j]);
}
std::int32_t jointUrad(int j, std::uint64_t t_us) {
  if (j < 3) return static_cast<std::int32_t>(std::lround(headRad(j, t_us) * 1e6));
  return 100000 * j;   // legs stand
}

struct Rig {
  std::unique_ptr<VisionObject> o = std::make_unique<VisionObject>();
  std::unique_ptr<vision::ColorTable> table = std::make_unique<vision::ColorTable>();
  std::vector<Published> got;
  Capture cap;
  explicit Rig(std::uint32_t wait_us) {
    vtest::makeSyntheticTable(*table);
    o->setColorTable(table.get());
    o->config().lines.color_mask = vtest::kTapeMask;
    o->config().sensor_wait_us = wait_us;
    got.reserve(256);
    cap.got = &got;
    static_cast<hal::SubjectBase*>(o->findPort("Lines", hal::Port::Kind::kSubject))->bind(&cap);
    hal::Context ctx;
    o->doInit(ctx);
    o->doStart();
  }
};

// Runs [0, end_us): motion frames, sensor messages (until sensor_stop_us)
// and camera frames in time order; returns the camera frames delivered.
std::uint32_t drive(Rig& rig, msg::CameraFrame& frame, std::uint64_t end_us, std::uint64_t sensor_stop_us) {
  const std::uint64_t motion = ers7::kMotionFramePeriodUs, cam = ers7::kCameraFramePeriodUs;
  const std::uint64_t sensor = motion * ers7::kFramesPerSensorMessage;
  std::uint64_t next_sensor = sensor, next_cam = cam;
  std::uint32_t frames = 0;
  while (next_sensor < end_us || next_cam < end_us) {
    if (next_sensor <= next_cam && next_sensor < end_us) {
      g_now_us = next_sensor;
      if (next_sensor < sensor_stop_us) {
        msg::SensorFrame s;
        std::memset(&s, 0, sizeof s);
        s.timestamp_us = next_sensor - sensor;   // the four motion frames before it
        s.num_frames = ers7::kFramesPerSensorMessage;
        for (std::uint32_t i = 0; i < ers7::kFramesPerSensorMessage; ++i)
          for (int j = 0; j < ers7::kNumJoints; ++j) s.joint_urad[i][j] = jointUrad(j, s.timestamp_us + i * motion);
        observer(*rig.o, "Sensor").deliver(&s);
      }
      next_sensor += sensor;
    } else {
      g_now_us = next_cam;
      frame.frame_number = frames++;
      frame.timestamp_us = next_cam;   // exposure
      observer(*rig.o, "Image").deliver(&frame);
      next_cam += cam;
    }
  }
  return frames;
}

double worstHeadErrorRad(const std::vector<Published>& got) {
  double worst = 0;
  for (const Published& p : got)
    for (int j = 0; j < 3; ++j)
      worst = std::max(worst, std::fabs(p.lines.head_urad[j] * 1e-6 - headRad(j, p.lines.timestamp_us)));
  return worst;
}

}  // namespace

// GIVEN a head scanning at up to 3.1 rad/s WHEN the Vision object waits for
// the sensor frame of each exposure THEN every LineSet carries the head
// angles at its exposure (within the 8 ms samples' interpolation error),
// in frame order, at most one sensor message late, without allocating.
TEST(VisionObjectMovingHead, AnglesAtExposureWhileTheHeadMoves) {
  auto frame = std::make_unique<msg::CameraFrame>();
  std::memset(frame.get(), 0, sizeof *frame);
  vtest::render(vtest::boxScene(104, 80, 1.2, 0.3), 8, 3, frame->data);

  Rig rig(vision::kSensorWaitUs);
  const long allocs = vtest::allocationCount();
  const std::uint32_t frames = drive(rig, *frame, 1000000, 1000000);
  EXPECT_EQ(vtest::allocationCount() - allocs, 0) << "allocation per frame";
  ASSERT_GE(frames, 29u);
  // The last frame waits for a sensor message after the end.
  EXPECT_LE(rig.o->heldFrames(), 1u);
  EXPECT_EQ(rig.got.size() + rig.o->heldFrames(), frames);
  EXPECT_GT(rig.o->counters().exposure_held, frames / 2) << "most exposures are newer than the newest sample";
  EXPECT_EQ(rig.o->counters().exposure_forced, 0u);
  EXPECT_EQ(rig.o->counters().exposure_extrapolated, 0u);
  for (std::size_t i = 0; i < rig.got.size(); ++i) {
    const Published& p = rig.got[i];
    EXPECT_EQ(p.lines.frame_number, i) << "frame order";
    EXPECT_GE(p.at_us, p.lines.timestamp_us);
    EXPECT_LE(p.at_us - p.lines.timestamp_us, (ers7::kFramesPerSensorMessage + 1) * ers7::kMotionFramePeriodUs)
        << "published with the first sensor message reaching its exposure";
    EXPECT_EQ(p.lines.num_segments, 3u);
    for (int j = 3; j < ers7::kNumJoints; ++j) EXPECT_EQ(p.lines.leg_urad[j - 3], 100000 * j);
  }
  const double worst = worstHeadErrorRad(rig.got);
  std::printf("head angle at exposure: worst error %.6f rad over %zu frames (held %u)\n", worst, rig.got.size(),
              rig.o->counters().exposure_held);
  // Linear interpolation between 8 ms samples: the chord's error is at most
  // a dt^2 / 8 = 19.7 rad/s^2 * (8 ms)^2 / 8 = 158 urad (the tilt's peak
  // acceleration), plus 1 urad of rounding.
  EXPECT_LT(worst, 160e-6);
  EXPECT_EQ(std::memcmp(&rig.got.back().lines, &rig.o->lastLineSet(), sizeof(msg::LineSet)), 0);
  // End of the stream: the held frame goes out with the newest angles.
  rig.o->flushPending();
  EXPECT_EQ(rig.got.size(), frames);
  EXPECT_EQ(rig.o->heldFrames(), 0u);

  // The same stream without waiting: the newest sample's angles, stale by
  // up to a sensor message while the head moves (what the wait fixes).
  Rig stale(0);
  drive(stale, *frame, 1000000, 1000000);
  const double stale_worst = worstHeadErrorRad(stale.got);
  std::printf("without waiting: worst error %.4f rad, %u frames extrapolated\n", stale_worst,
              stale.o->counters().exposure_extrapolated);
  EXPECT_GT(stale_worst, 0.05);
  EXPECT_GT(stale.o->counters().exposure_extrapolated, frames / 2);
}

// GIVEN sensor messages that stop WHEN camera frames keep coming THEN at
// most kMaxHeld frames are held: older ones go out with the newest angles
// (counted), and exposures far past the history are not held at all.
TEST(VisionObjectMovingHead, HoldIsBoundedWhenSensorFramesStop) {
  auto frame = std::make_unique<msg::CameraFrame>();
  std::memset(frame.get(), 0, sizeof *frame);
  Rig rig(vision::kSensorWaitUs);
  const std::uint32_t frames = drive(rig, *frame, 600000, 300000);
  EXPECT_LE(rig.o->heldFrames(), VisionObject::kMaxHeld);
  EXPECT_EQ(rig.got.size() + rig.o->heldFrames(), frames);
  EXPECT_GT(rig.o->counters().exposure_forced + rig.o->counters().exposure_extrapolated, 0u);
  for (std::size_t i = 0; i < rig.got.size(); ++i) EXPECT_EQ(rig.got[i].lines.frame_number, i);
  // Angles of frames after the stop: the newest sample's (the 280 ms motion
  // frame, in the message of 288 ms).
  const Published& last = rig.got.back();
  ASSERT_GT(last.lines.timestamp_us, 300000u);
  EXPECT_EQ(last.lines.head_urad[0], jointUrad(0, 280000));
  rig.o->flushPending();
  EXPECT_EQ(rig.got.size(), frames);
}

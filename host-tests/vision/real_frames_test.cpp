// The real ERS-7 frames (../shared/data/ers7/frames) segmented with the real
// Tekkotsu table: every pixel equals the lookup computed here independently.
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "hal/ers7/robot.h"
#include "tools/imageio/imageio.h"
#include "vision/segment.h"

using namespace hakobu;

namespace {

std::string dataDir() { return std::string(HAKOBU_SHARED_DATA) + "/ers7/"; }

bool haveData() {
  std::FILE* f = std::fopen((dataDir() + "frames/frame1.yuv.png").c_str(), "rb");
  if (!f) return false;
  std::fclose(f);
  return true;
}

// The .tm read here byte by byte, without the library's loader.
std::vector<std::uint8_t> rawTable() {
  std::FILE* f = std::fopen((dataDir() + "7general.tm").c_str(), "rb");
  std::vector<std::uint8_t> b(70000);
  const std::size_t n = std::fread(b.data(), 1, b.size(), f);
  std::fclose(f);
  b.resize(n);
  return std::vector<std::uint8_t>(b.end() - 65536, b.end());
}

}  // namespace

TEST(RealFrames, EveryPixelIsTheTableLookup) {
  if (!haveData()) GTEST_SKIP() << "no real frames in " << dataDir();
  auto table = std::make_unique<vision::ColorTable>();
  vision::LoadError e;
  ASSERT_TRUE(table->load((dataDir() + "7general.tm").c_str(), (dataDir() + "default.col").c_str(), e))
      << e.text;
  const auto raw = rawTable();
  auto buf = std::make_unique<vision::SegmentBuffers>();
  std::vector<std::uint8_t> bands(ers7::kFrameBytes);
  for (int k = 1; k <= 4; ++k) {
    const std::string path = dataDir() + "frames/frame" + std::to_string(k) + ".yuv.png";
    imageio::YuvImage im;
    std::string err;
    ASSERT_TRUE(imageio::readYuvPng(path, im, err)) << err;
    ASSERT_EQ(im.width, 208);
    ASSERT_EQ(im.height, 160);
    ASSERT_TRUE(imageio::toBands(im, bands.data(), err)) << err;
    // Both inputs: the band layout and the planar planes.
    for (int pass = 0; pass < 2; ++pass) {
      const vision::YuvView v = pass == 0 ? vision::bandView(bands.data())
                                          : vision::planarView(im.y.data(), im.u.data(), im.v.data(),
                                                               im.width, im.height);
      ASSERT_TRUE(vision::segment(*table, v, *buf));
      int counts[8] = {};
      for (int y = 0; y < 160; ++y)
        for (int x = 0; x < 208; ++x) {
          const std::size_t i = static_cast<std::size_t>(y) * 208 + x;
          const int Y = im.y[i], U = im.u[i], V = im.v[i];
          const int want = raw[((Y >> 4) << 12) | ((U >> 2) << 6) | (V >> 2)];
          ASSERT_EQ(buf->classAt(x, y), want) << path << " pixel " << x << "," << y;
          ++counts[want & 7];
        }
      if (pass == 0) {
        // The frames show pink tape or eggs: some pink, and more than noise.
        EXPECT_GT(counts[5], 50) << path;
        std::uint32_t area = 0;
        for (std::uint32_t r = 0; r < buf->num_regions; ++r) area += buf->regions[r].area;
        EXPECT_EQ(area, 208u * 160u - counts[0]) << path;
      }
    }
  }
}

TEST(RealFrames, ImageIoRoundTrip) {
  if (!haveData()) GTEST_SKIP() << "no real frames in " << dataDir();
  imageio::YuvImage a, b;
  std::string err;
  ASSERT_TRUE(imageio::readYuvPng(dataDir() + "frames/frame3.yuv.png", a, err)) << err;
  std::vector<std::uint8_t> bands(ers7::kFrameBytes);
  ASSERT_TRUE(imageio::toBands(a, bands.data(), err));
  const std::string raw = "/tmp/hakobu_vision_frame3.raw", png = "/tmp/hakobu_vision_frame3.png";
  ASSERT_TRUE(imageio::writeBandRaw(raw, bands.data(), err)) << err;
  std::vector<std::uint8_t> back;
  ASSERT_TRUE(imageio::readBandRaw(raw, back, err)) << err;
  imageio::fromBands(back.data(), b);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.u, b.u);
  EXPECT_EQ(a.v, b.v);
  ASSERT_TRUE(imageio::writeYuvPng(png, b, err)) << err;
  imageio::YuvImage c;
  ASSERT_TRUE(imageio::readYuvPng(png, c, err)) << err;
  EXPECT_EQ(a.y, c.y);
  EXPECT_EQ(a.v, c.v);
  EXPECT_FALSE(imageio::readBandRaw(png, back, err));
  EXPECT_NE(err.find("a raw ERS-7 layer-H frame is 199680 bytes"), std::string::npos) << err;
  std::remove(raw.c_str());
  std::remove(png.c_str());
}

// `hakobu segment`, `hakobu lines --json` and `hakobu calibrate` end to end
// on the real frames (skipped without ../shared/data).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "tools/imageio/imageio.h"

namespace {

std::string dataDir() { return std::string(HAKOBU_SHARED_DATA) + "/ers7/"; }
bool haveData() {
  std::FILE* f = std::fopen((dataDir() + "frames/frame3.yuv.png").c_str(), "rb");
  if (!f) return false;
  std::fclose(f);
  return true;
}

std::string run(const std::string& args, int& status) {
  const std::string cmd = std::string(HAKOBU_CLI) + " " + args + " 2>&1";
  std::FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  status = pclose(p);
  return out;
}

std::string tables() { return "--tm " + dataDir() + "7general.tm --col " + dataDir() + "default.col "; }

}  // namespace

TEST(VisionCli, LinesJsonIsOneObjectAsSpecified) {
  if (!haveData()) GTEST_SKIP() << "no real frames";
  int st;
  const std::string out = run("lines " + tables() + "--yuv-png " + dataDir() + "frames/frame3.yuv.png --json --overlay /tmp/hakobu_vision_ov.png", st);
  ASSERT_EQ(st, 0) << out;
  ASSERT_EQ(out.rfind("{\"width\":208,\"height\":160,\"lines\":[", 0), 0u) << out;
  ASSERT_EQ(out.substr(out.size() - 3), "]}\n") << out;
  EXPECT_EQ(out.find('\n'), out.size() - 1) << "exactly one line";
  for (const char* key : {"\"color\":\"", "\"x1\":", "\"y1\":", "\"x2\":", "\"y2\":", "\"valid1\":", "\"valid2\":",
                          "\"width_px\":"})
    EXPECT_NE(out.find(key), std::string::npos) << key;
  EXPECT_NE(out.find("\"color\":\"pink\""), std::string::npos) << "frame3 has pink tape";
  hakobu::imageio::RgbImage ov;
  std::string err;
  ASSERT_TRUE(hakobu::imageio::readRgbPng("/tmp/hakobu_vision_ov.png", ov, err)) << err;
  EXPECT_EQ(ov.width, 208 * 3);
  std::remove("/tmp/hakobu_vision_ov.png");
}

TEST(VisionCli, SegmentWritesColImageAndCalibrateLearnsItBack) {
  if (!haveData()) GTEST_SKIP() << "no real frames";
  int st;
  const std::string seg = "/tmp/hakobu_vision_seg.png";
  std::string out = run("segment " + tables() + "--yuv-png " + dataDir() + "frames/frame3.yuv.png --out " + seg, st);
  ASSERT_EQ(st, 0) << out;
  hakobu::imageio::RgbImage im;
  std::string err;
  ASSERT_TRUE(hakobu::imageio::readRgbPng(seg, im, err)) << err;
  ASSERT_EQ(im.width, 208);
  // The class image is a label image: calibrating from it gives a table that
  // reproduces it on held-out pixels.
  out = run("calibrate --col " + dataDir() + "default.col --frame " + dataDir() + "frames/frame3.yuv.png --labels " +
                seg + " --out-tm /tmp/hakobu_vision_cal.tm --out-col /tmp/hakobu_vision_cal.col",
            st);
  ASSERT_EQ(st, 0) << out;
  EXPECT_NE(out.find("pink"), std::string::npos) << out;
  EXPECT_NE(out.find("precision"), std::string::npos) << out;
  // A label image in a colour no class has is refused, naming the file.
  hakobu::imageio::RgbImage bad = im;
  bad.at(10, 10)[0] = 1, bad.at(10, 10)[1] = 2, bad.at(10, 10)[2] = 3;
  ASSERT_TRUE(hakobu::imageio::writeRgbPng("/tmp/hakobu_vision_bad.png", bad, err));
  out = run("calibrate --col " + dataDir() + "default.col --frame " + dataDir() +
                "frames/frame3.yuv.png --labels /tmp/hakobu_vision_bad.png --out-tm /tmp/hakobu_vision_cal.tm",
            st);
  EXPECT_NE(st, 0);
  EXPECT_NE(out.find("hakobu_vision_bad.png: 1 pixels (first at x 10, y 10) have colour (1 2 3)"), std::string::npos)
      << out;
  // A bad table is refused with the loader's message.
  out = run("lines --tm " + dataDir() + "default.col --col " + dataDir() + "default.col --yuv-png " + dataDir() +
                "frames/frame3.yuv.png --json",
            st);
  EXPECT_NE(st, 0);
  EXPECT_NE(out.find("not a threshold map"), std::string::npos) << out;
  for (const char* f : {"/tmp/hakobu_vision_seg.png", "/tmp/hakobu_vision_bad.png", "/tmp/hakobu_vision_cal.tm",
                        "/tmp/hakobu_vision_cal.col"})
    std::remove(f);
}

// Calibrate's option errors name the option; no table is written.
TEST(VisionCli, CalibrateOptionErrorsNameTheOption) {
  int st = 0;
  std::remove("/tmp/hakobu_vision_never.tm");
  std::string out = run("calibrate --col x.col --out-tm /tmp/hakobu_vision_never.tm --holdout every", st);
  EXPECT_NE(st, 0);
  EXPECT_NE(out.find("hakobu calibrate: --holdout needs a whole number from 0 to 1000000, not 'every'"),
            std::string::npos) << out;
  out = run("calibrate --col x.col --out-tm /tmp/hakobu_vision_never.tm --samples s.txt --fill 17", st);
  EXPECT_NE(st, 0);
  EXPECT_NE(out.find("--fill needs a whole number from 0 to 16, not '17'"), std::string::npos) << out;
  out = run("calibrate --col x.col --out-tm /tmp/hakobu_vision_never.tm --samples s.txt --holdout 1", st);
  EXPECT_NE(st, 0);
  EXPECT_NE(out.find("--holdout must be 0 (none) or at least 2, not 1"), std::string::npos) << out;
  out = run("calibrate --col x.col --out-tm /tmp/hakobu_vision_never.tm --labels", st);
  EXPECT_NE(st, 0);
  EXPECT_NE(out.find("hakobu calibrate: --labels needs a value"), std::string::npos) << out;
  out = run("calibrate --col x.col --out-tm /tmp/hakobu_vision_never.tm --lables l.png", st);
  EXPECT_NE(st, 0);
  EXPECT_NE(out.find("hakobu calibrate: unknown option '--lables'"), std::string::npos) << out;
  out = run("calibrate --col x.col --out-tm /tmp/hakobu_vision_never.tm --frame a.png --frame b.png --labels c.png", st);
  EXPECT_NE(st, 0);
  EXPECT_NE(out.find("2 --frame but 1 --labels"), std::string::npos) << out;
  std::FILE* f = std::fopen("/tmp/hakobu_vision_never.tm", "rb");
  EXPECT_EQ(f, nullptr) << "a refused calibration wrote a table";
  if (f) std::fclose(f);
}

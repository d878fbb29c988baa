// Image files for hakobu's host tools (simulator, replay, vision commands).
//
//   YuvImage       planar 8-bit Y, U (=Cb), V (=Cr), each width*height bytes
//   readYuvPng     a YUV-PNG in the EasyTrain convention: R=Y, G=U=Cb, B=V=Cr
//   writeYuvPng    the same convention back
//   toBands        YuvImage (208x160) -> robot band layout (msg::CameraFrame::data):
//                  rows of Y_LL, Cr, Cb, Y_LH, Y_HL, Y_HH; high-pass bands 128
//   fromBands      band layout -> YuvImage (Y_LL, Cb, Cr)
//   readBandRaw    a raw layer-H frame file of exactly ers7::kFrameBytes bytes
//   writeBandRaw   the same
//   readFrame      either of the two file kinds into a YuvImage
//   toRgb          BT.601 YUV -> RGB for viewing (RgbImage, interleaved R,G,B)
//   writeRgbPng / readRgbPng  plain RGB PNG files (R,G,B order in memory)
// Functions return false and set `err` to a message naming the file on failure.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace hakobu::imageio {

struct YuvImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> y, u, v;   // planes, row stride = width; U = Cb, V = Cr
  void resize(int w, int h);
};

struct RgbImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;       // interleaved R, G, B; row stride = 3 * width
  void resize(int w, int h);
  std::uint8_t* at(int x, int y) { return rgb.data() + 3 * (static_cast<std::size_t>(y) * width + x); }
  const std::uint8_t* at(int x, int y) const { return rgb.data() + 3 * (static_cast<std::size_t>(y) * width + x); }
};

bool readYuvPng(const std::string& path, YuvImage& out, std::string& err);
bool writeYuvPng(const std::string& path, const YuvImage& im, std::string& err);

// Band layout: `bands` holds ers7::kFrameBytes bytes; the image must be 208x160.
bool toBands(const YuvImage& im, std::uint8_t* bands, std::string& err);
void fromBands(const std::uint8_t* bands, YuvImage& out);
bool readBandRaw(const std::string& path, std::vector<std::uint8_t>& bands, std::string& err);
bool writeBandRaw(const std::string& path, const std::uint8_t* bands, std::string& err);

// A frame file: a YUV-PNG (band_raw false) or a raw layer-H band frame.
bool readFrame(const std::string& path, bool band_raw, YuvImage& out, std::string& err);

RgbImage toRgb(const YuvImage& im);
bool writeRgbPng(const std::string& path, const RgbImage& im, std::string& err);
bool readRgbPng(const std::string& path, RgbImage& out, std::string& err);

}  // namespace hakobu::imageio

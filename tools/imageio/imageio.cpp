#include "tools/imageio/imageio.h"

#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "hal/ers7/robot.h"

namespace hakobu::imageio {

void YuvImage::resize(int w, int h) {
  width = w;
  height = h;
  const std::size_t n = static_cast<std::size_t>(w) * h;
  y.assign(n, 0);
  u.assign(n, 128);
  v.assign(n, 128);
}

void RgbImage::resize(int w, int h) {
  width = w;
  height = h;
  rgb.assign(static_cast<std::size_t>(w) * h * 3, 0);
}

static bool readColor(const std::string& path, cv::Mat& bgr, std::string& err) {
  cv::Mat m = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (m.empty()) {
    err = path + ": cannot read as an image";
    return false;
  }
  if (m.depth() != CV_8U) {
    err = path + ": not an 8-bit image";
    return false;
  }
  if (m.channels() == 4) {
    std::vector<cv::Mat> ch;
    cv::split(m, ch);
    ch.pop_back();
    cv::merge(ch, m);
  }
  if (m.channels() != 3) {
    err = path + ": has " + std::to_string(m.channels()) + " channels, expected 3";
    return false;
  }
  bgr = m;
  return true;
}

bool readYuvPng(const std::string& path, YuvImage& out, std::string& err) {
  cv::Mat m;
  if (!readColor(path, m, err)) return false;
  out.resize(m.cols, m.rows);
  for (int r = 0; r < m.rows; ++r)
    for (int c = 0; c < m.cols; ++c) {
      const cv::Vec3b p = m.at<cv::Vec3b>(r, c);   // OpenCV order B, G, R
      const std::size_t i = static_cast<std::size_t>(r) * m.cols + c;
      out.y[i] = p[2];   // R = Y
      out.u[i] = p[1];   // G = U = Cb
      out.v[i] = p[0];   // B = V = Cr
    }
  return true;
}

bool writeYuvPng(const std::string& path, const YuvImage& im, std::string& err) {
  cv::Mat m(im.height, im.width, CV_8UC3);
  for (int r = 0; r < im.height; ++r)
    for (int c = 0; c < im.width; ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * im.width + c;
      m.at<cv::Vec3b>(r, c) = cv::Vec3b(im.v[i], im.u[i], im.y[i]);
    }
  if (!cv::imwrite(path, m)) {
    err = path + ": cannot write";
    return false;
  }
  return true;
}

bool toBands(const YuvImage& im, std::uint8_t* bands, std::string& err) {
  if (im.width != ers7::kImageWidth || im.height != ers7::kImageHeight) {
    err = "band layout needs a " + std::to_string(ers7::kImageWidth) + "x" +
          std::to_string(ers7::kImageHeight) + " image, got " + std::to_string(im.width) + "x" +
          std::to_string(im.height);
    return false;
  }
  const int w = ers7::kImageWidth;
  for (int r = 0; r < im.height; ++r) {
    std::uint8_t* row = bands + static_cast<std::size_t>(r) * ers7::kRowStride;
    for (int c = 0; c < w; ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * w + c;
      row[ers7::kBandY * w + c] = im.y[i];
      row[ers7::kBandCr * w + c] = im.v[i];
      row[ers7::kBandCb * w + c] = im.u[i];
      row[ers7::kBandYLH * w + c] = 128;
      row[ers7::kBandYHL * w + c] = 128;
      row[ers7::kBandYHH * w + c] = 128;
    }
  }
  return true;
}

void fromBands(const std::uint8_t* bands, YuvImage& out) {
  const int w = ers7::kImageWidth;
  out.resize(w, ers7::kImageHeight);
  for (int r = 0; r < ers7::kImageHeight; ++r) {
    const std::uint8_t* row = bands + static_cast<std::size_t>(r) * ers7::kRowStride;
    for (int c = 0; c < w; ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * w + c;
      out.y[i] = row[ers7::kBandY * w + c];
      out.v[i] = row[ers7::kBandCr * w + c];
      out.u[i] = row[ers7::kBandCb * w + c];
    }
  }
}

bool readBandRaw(const std::string& path, std::vector<std::uint8_t>& bands, std::string& err) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) {
    err = path + ": cannot open";
    return false;
  }
  bands.assign(ers7::kFrameBytes + 1, 0);
  const std::size_t n = std::fread(bands.data(), 1, bands.size(), f);
  std::fclose(f);
  if (n != static_cast<std::size_t>(ers7::kFrameBytes)) {
    err = path + ": " + std::to_string(n > static_cast<std::size_t>(ers7::kFrameBytes) ? ers7::kFrameBytes + 1 : n) +
          (n > static_cast<std::size_t>(ers7::kFrameBytes) ? "+" : "") +
          " bytes; a raw ERS-7 layer-H frame is " + std::to_string(ers7::kFrameBytes) + " bytes";
    return false;
  }
  bands.resize(ers7::kFrameBytes);
  return true;
}

bool writeBandRaw(const std::string& path, const std::uint8_t* bands, std::string& err) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) {
    err = path + ": cannot create";
    return false;
  }
  bool ok = std::fwrite(bands, 1, ers7::kFrameBytes, f) == static_cast<std::size_t>(ers7::kFrameBytes);
  ok = std::fclose(f) == 0 && ok;
  if (!ok) err = path + ": write error";
  return ok;
}

bool readFrame(const std::string& path, bool band_raw, YuvImage& out, std::string& err) {
  if (!band_raw) return readYuvPng(path, out, err);
  std::vector<std::uint8_t> bands;
  if (!readBandRaw(path, bands, err)) return false;
  fromBands(bands.data(), out);
  return true;
}

static std::uint8_t clamp8(int v) { return static_cast<std::uint8_t>(v < 0 ? 0 : v > 255 ? 255 : v); }

RgbImage toRgb(const YuvImage& im) {
  RgbImage out;
  out.resize(im.width, im.height);
  for (std::size_t i = 0; i < im.y.size(); ++i) {
    // BT.601 in 1/1024: R = Y + 1.402 V', G = Y - 0.344 U' - 0.714 V', B = Y + 1.772 U'.
    const int y = im.y[i], u = im.u[i] - 128, v = im.v[i] - 128;
    out.rgb[3 * i + 0] = clamp8(y + ((1436 * v + 512) >> 10));
    out.rgb[3 * i + 1] = clamp8(y - ((352 * u + 731 * v + 512) >> 10));
    out.rgb[3 * i + 2] = clamp8(y + ((1815 * u + 512) >> 10));
  }
  return out;
}

bool writeRgbPng(const std::string& path, const RgbImage& im, std::string& err) {
  cv::Mat m(im.height, im.width, CV_8UC3);
  for (int r = 0; r < im.height; ++r)
    for (int c = 0; c < im.width; ++c) {
      const std::uint8_t* p = im.at(c, r);
      m.at<cv::Vec3b>(r, c) = cv::Vec3b(p[2], p[1], p[0]);
    }
  if (!cv::imwrite(path, m)) {
    err = path + ": cannot write";
    return false;
  }
  return true;
}

bool readRgbPng(const std::string& path, RgbImage& out, std::string& err) {
  cv::Mat m;
  if (!readColor(path, m, err)) return false;
  out.resize(m.cols, m.rows);
  for (int r = 0; r < m.rows; ++r)
    for (int c = 0; c < m.cols; ++c) {
      const cv::Vec3b p = m.at<cv::Vec3b>(r, c);
      std::uint8_t* q = out.at(c, r);
      q[0] = p[2];
      q[1] = p[1];
      q[2] = p[0];
    }
  return true;
}

}  // namespace hakobu::imageio

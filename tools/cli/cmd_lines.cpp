// hakobu lines: the line segments of one frame, as JSON or a table, with an
// optional overlay for a person to look at.
#include <cstdio>
#include <cstring>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "tools/cli/command.h"
#include "tools/imageio/imageio.h"
#include "vision/lines.h"
#include "vision/segment.h"

using namespace hakobu;

static int usage(std::FILE* out) {
  std::fprintf(out,
               "usage: hakobu lines --tm FILE --col FILE (--yuv-png FRAME.png | --band-raw FRAME.raw)\n"
               "                    [--json] [--overlay OUT.png] [--colors NAME,NAME...]\n"
               "\n"
               "Finds the line segments per colour class.  Coordinates are the frame's own\n"
               "(distorted) pixels, origin at the top-left pixel's corner, x right, y down;\n"
               "end 1 has the smaller x (smaller y on a tie).  An end is valid only where the\n"
               "tape's real end was seen (not the border, not an occluder).\n"
               "  --json      print exactly one JSON object:\n"
               "              {\"width\":W,\"height\":H,\"lines\":[{\"color\":..,\"x1\":..,\"y1\":..,\n"
               "               \"x2\":..,\"y2\":..,\"valid1\":..,\"valid2\":..,\"width_px\":..},...]}\n"
               "  --overlay   the frame in RGB (x3) with the segments: valid ends round,\n"
               "              invalid ends square\n"
               "  --colors    classes to look in (default: every class but class 0)\n");
  return out == stdout ? 0 : 2;
}

static const char* endName(vision::EndState s) {
  switch (s) {
    case vision::EndState::kFree: return "free";
    case vision::EndState::kBorder: return "border";
    case vision::EndState::kOccluded: return "occluded";
    case vision::EndState::kUnknown: return "unknown";
  }
  return "?";
}

static void jsonString(const char* s) {
  std::putchar('"');
  for (; *s; ++s) {
    if (*s == '"' || *s == '\\') std::putchar('\\');
    if (static_cast<unsigned char>(*s) < 0x20) {
      std::printf("\\u%04x", *s);
      continue;
    }
    std::putchar(*s);
  }
  std::putchar('"');
}

static int runLines(int argc, char** argv) {
  if (cli::wantsHelp(argc, argv)) return usage(stdout);
  const char *tm = nullptr, *col = nullptr, *png = nullptr, *raw = nullptr, *overlay = nullptr,
             *colors = nullptr;
  bool json = false;
  const cli::Option opts[] = {
      {"--tm", &tm, nullptr},
      {"--col", &col, nullptr},
      {"--yuv-png", &png, nullptr},
      {"--band-raw", &raw, nullptr},
      {"--overlay", &overlay, nullptr},
      {"--colors", &colors, nullptr},
      {"--json", nullptr, &json}};
  if (!cli::parseOptions("lines", argc, argv, opts)) return usage(stderr);
  if (!tm || !col || (!png == !raw)) {
    std::fprintf(stderr, "hakobu lines: need --tm, --col and one of --yuv-png/--band-raw\n");
    return usage(stderr);
  }
  auto table = std::make_unique<vision::ColorTable>();
  vision::LoadError lerr;
  if (!table->load(tm, col, lerr)) {
    std::fprintf(stderr, "hakobu lines: %s\n", lerr.text);
    return 1;
  }
  vision::LineParams params;
  if (colors) {
    params.color_mask = 0;
    std::string list = colors;
    std::size_t pos = 0;
    while (pos <= list.size()) {
      const std::size_t comma = list.find(',', pos);
      const std::string name = list.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
      const int c = table->findClass(name.c_str());
      if (c < 0) {
        std::fprintf(stderr, "hakobu lines: --colors: '%s' is not a class of %s\n", name.c_str(), col);
        return 2;
      }
      params.color_mask |= 1u << c;
      if (comma == std::string::npos) break;
      pos = comma + 1;
    }
  }
  const char* frame_path = png ? png : raw;
  imageio::YuvImage im;
  std::string err;
  if (!imageio::readFrame(frame_path, raw != nullptr, im, err)) {
    std::fprintf(stderr, "hakobu lines: %s\n", err.c_str());
    return 1;
  }
  auto seg = std::make_unique<vision::SegmentBuffers>();
  auto lines = std::make_unique<vision::LineBuffers>();
  if (!vision::segment(*table, vision::planarView(im.y.data(), im.u.data(), im.v.data(), im.width, im.height),
                       *seg)) {
    std::fprintf(stderr, "hakobu lines: %s: %dx%d is larger than %dx%d\n", frame_path, im.width, im.height,
                 vision::SegmentBuffers::kMaxWidth, vision::SegmentBuffers::kMaxHeight);
    return 1;
  }
  vision::extractLines(*seg, *table, params, *lines);

  if (json) {
    std::printf("{\"width\":%d,\"height\":%d,\"lines\":[", im.width, im.height);
    for (std::uint32_t i = 0; i < lines->num_lines; ++i) {
      const vision::Line& l = lines->lines[i];
      std::printf("%s{\"color\":", i ? "," : "");
      jsonString(table->colorClass(l.color).name);
      std::printf(",\"x1\":%.2f,\"y1\":%.2f,\"x2\":%.2f,\"y2\":%.2f,\"valid1\":%s,\"valid2\":%s,\"width_px\":%.2f}",
                  l.x1_q8 / 256.0, l.y1_q8 / 256.0, l.x2_q8 / 256.0, l.y2_q8 / 256.0,
                  (l.flags & vision::Line::kValid1) ? "true" : "false",
                  (l.flags & vision::Line::kValid2) ? "true" : "false", l.width_q8 / 256.0);
    }
    std::printf("]}\n");
  } else {
    std::printf("%s: %dx%d, %u segments\n", frame_path, im.width, im.height, lines->num_lines);
    std::printf("%-12s %8s %8s %8s %8s %6s %6s %-9s %-9s %s\n", "colour", "x1", "y1", "x2", "y2", "width",
                "rms", "end1", "end2", "flags");
    for (std::uint32_t i = 0; i < lines->num_lines; ++i) {
      const vision::Line& l = lines->lines[i];
      std::printf("%-12s %8.2f %8.2f %8.2f %8.2f %6.2f %6.2f %-9s %-9s %s\n", table->colorClass(l.color).name,
                  l.x1_q8 / 256.0, l.y1_q8 / 256.0, l.x2_q8 / 256.0, l.y2_q8 / 256.0, l.width_q8 / 256.0,
                  l.residual_q8 / 256.0, endName(l.end1), endName(l.end2),
                  (l.flags & vision::Line::kBridged) ? "bridged" : "");
    }
    if (lines->dropped) std::printf("%u more segments did not fit\n", lines->dropped);
  }

  if (overlay) {
    const int k = 3;   // upscaled so a person can see the ends
    const imageio::RgbImage rgb = imageio::toRgb(im);
    cv::Mat small(im.height, im.width, CV_8UC3);
    for (int y = 0; y < im.height; ++y)
      for (int x = 0; x < im.width; ++x) {
        const std::uint8_t* p = rgb.at(x, y);
        small.at<cv::Vec3b>(y, x) = cv::Vec3b(p[2], p[1], p[0]);
      }
    cv::Mat big;
    cv::resize(small, big, cv::Size(im.width * k, im.height * k), 0, 0, cv::INTER_NEAREST);
    const int shift = 8;   // sub-pixel drawing: coordinates in 1/256 px
    for (std::uint32_t i = 0; i < lines->num_lines; ++i) {
      const vision::Line& l = lines->lines[i];
      const vision::ColorClass& c = table->colorClass(l.color);
      const cv::Scalar colour(c.b, c.g, c.r);
      const cv::Point a(l.x1_q8 * k, l.y1_q8 * k), b(l.x2_q8 * k, l.y2_q8 * k);
      cv::line(big, a, b, cv::Scalar(0, 0, 0), 4, cv::LINE_AA, shift);
      cv::line(big, a, b, colour, 2, cv::LINE_AA, shift);
      const bool valid[2] = {(l.flags & vision::Line::kValid1) != 0, (l.flags & vision::Line::kValid2) != 0};
      const cv::Point ends[2] = {a, b};
      for (int e = 0; e < 2; ++e) {
        const cv::Scalar mark = valid[e] ? cv::Scalar(255, 255, 255) : cv::Scalar(0, 0, 255);
        if (valid[e]) {
          cv::circle(big, ends[e], 5 << shift, mark, 2, cv::LINE_AA, shift);
        } else {
          const cv::Point d(5 << shift, 5 << shift);
          cv::rectangle(big, ends[e] - d, ends[e] + d, mark, 2, cv::LINE_8, shift);
        }
      }
    }
    if (!cv::imwrite(overlay, big)) {
      std::fprintf(stderr, "hakobu lines: %s: cannot write\n", overlay);
      return 1;
    }
  }
  return 0;
}
HAKOBU_COMMAND(lines, "find line segments per colour in a camera frame", runLines);

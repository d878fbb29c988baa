// hakobu calibrate: learns a colour table (.tm) from labelled examples and
// reports how well it classifies pixels it did not learn from.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "tools/cli/command.h"
#include "tools/imageio/imageio.h"
#include "vision/color_table.h"

using namespace hakobu;

namespace {

int usage(std::FILE* out) {
  std::fprintf(out,
               "usage: hakobu calibrate --col CLASSES.col --out-tm OUT.tm [--out-col OUT.col]\n"
               "                        [--frame F.yuv.png --labels L.png]... [--samples FILE]...\n"
               "                        [--holdout N] [--fill R]\n"
               "\n"
               "Learns a threshold map from labelled examples.  CLASSES.col names the classes\n"
               "and their colours (index (R G B) \"name\" minArea mergeDensity).\n"
               "  --frame/--labels  a YUV-PNG frame (R=Y, G=U=Cb, B=V=Cr) and a label image of\n"
               "                    the same size: a pixel painted in a class's .col colour is\n"
               "                    an example of that class (class 0's colour: an example of\n"
               "                    nothing); black (0 0 0) is unlabelled.  Any other colour is\n"
               "                    refused.\n"
               "  --samples FILE    lines \"Y U V name\" (0-255 each, U = Cb, V = Cr); # comments\n"
               "  --holdout N       every Nth example is held out to measure precision and\n"
               "                    recall per class (default 5; 0: none)\n"
               "  --fill R          cells no example fell in take the majority of their\n"
               "                    neighbours, R rounds (default 2)\n");
  return out == stdout ? 0 : 2;
}

struct Example {
  std::uint8_t y, u, v, cls;
};

bool readSamples(const char* path, const vision::ColorTable& table, std::vector<Example>& out,
                 std::string& err) {
  std::FILE* f = std::fopen(path, "r");
  if (!f) {
    err = std::string(path) + ": cannot open";
    return false;
  }
  char line[256];
  int n = 0;
  while (std::fgets(line, sizeof line, f)) {
    ++n;
    char* p = line;
    while (*p == ' ' || *p == '\t') ++p;
    if (*p == '#' || *p == '\n' || *p == '\0' || *p == '\r') continue;
    unsigned y, u, v;
    char name[64];
    char extra[2];
    const int got = std::sscanf(p, "%u %u %u %63s %1s", &y, &u, &v, name, extra);
    if (got != 4) {
      err = std::string(path) + ":" + std::to_string(n) + ": expected \"Y U V name\"";
      std::fclose(f);
      return false;
    }
    if (y > 255 || u > 255 || v > 255) {
      err = std::string(path) + ":" + std::to_string(n) + ": Y, U and V must be 0-255";
      std::fclose(f);
      return false;
    }
    const int c = table.findClass(name);
    if (c < 0) {
      err = std::string(path) + ":" + std::to_string(n) + ": '" + name + "' is not a class of the .col file";
      std::fclose(f);
      return false;
    }
    out.push_back({static_cast<std::uint8_t>(y), static_cast<std::uint8_t>(u), static_cast<std::uint8_t>(v),
                   static_cast<std::uint8_t>(c)});
  }
  std::fclose(f);
  return true;
}

bool readLabelled(const char* frame, const char* labels, const vision::ColorTable& table,
                  std::vector<Example>& out, std::string& err) {
  imageio::YuvImage im;
  imageio::RgbImage lab;
  if (!imageio::readYuvPng(frame, im, err)) return false;
  if (!imageio::readRgbPng(labels, lab, err)) return false;
  if (im.width != lab.width || im.height != lab.height) {
    err = std::string(labels) + ": " + std::to_string(lab.width) + "x" + std::to_string(lab.height) +
          " but the frame " + frame + " is " + std::to_string(im.width) + "x" + std::to_string(im.height);
    return false;
  }
  for (int y = 0; y < lab.height; ++y)
    for (int x = 0; x < lab.width; ++x) {
      const std::uint8_t* p = lab.at(x, y);
      if (p[0] == 0 && p[1] == 0 && p[2] == 0) continue;
      int cls = -1;
      for (int c = 0; c < table.numClasses(); ++c) {
        const vision::ColorClass& k = table.colorClass(c);
        if (k.r == p[0] && k.g == p[1] && k.b == p[2]) {
          cls = c;
          break;
        }
      }
      if (cls < 0) {
        // Count them all for the message.
        std::size_t count = 0;
        for (std::size_t i = 0; i < lab.rgb.size(); i += 3)
          count += lab.rgb[i] == p[0] && lab.rgb[i + 1] == p[1] && lab.rgb[i + 2] == p[2];
        char buf[320];
        std::snprintf(buf, sizeof buf,
                      "%s: %zu pixels (first at x %d, y %d) have colour (%u %u %u), which is no class "
                      "colour of the .col file and not black (unlabelled); paint labels in the .col "
                      "colours exactly (no anti-aliasing)",
                      labels, count, x, y, p[0], p[1], p[2]);
        err = buf;
        return false;
      }
      const std::size_t i = static_cast<std::size_t>(y) * im.width + x;
      out.push_back({im.y[i], im.u[i], im.v[i], static_cast<std::uint8_t>(cls)});
    }
  return true;
}

}  // namespace

static int runCalibrate(int argc, char** argv) {
  if (cli::wantsHelp(argc, argv)) return usage(stdout);
  const char *col = nullptr, *out_tm = nullptr, *out_col = nullptr, *holdout_text = nullptr, *fill_text = nullptr;
  std::vector<const char*> frames, labels, samples;
  const cli::Option opts[] = {
      {"--col", &col, nullptr},           {"--out-tm", &out_tm, nullptr},
      {"--out-col", &out_col, nullptr},   {"--frame", nullptr, nullptr, &frames},
      {"--labels", nullptr, nullptr, &labels}, {"--samples", nullptr, nullptr, &samples},
      {"--holdout", &holdout_text, nullptr}, {"--fill", &fill_text, nullptr},
  };
  if (!cli::parseOptions("calibrate", argc, argv, opts)) return usage(stderr);
  long long holdout = 5, fill = 2;
  if (holdout_text && !cli::parseInteger("calibrate", "--holdout", holdout_text, 0, 1000000, &holdout)) return 2;
  if (fill_text && !cli::parseInteger("calibrate", "--fill", fill_text, 0, 16, &fill)) return 2;
  if (!col || !out_tm) {
    std::fprintf(stderr, "hakobu calibrate: need --col and --out-tm\n");
    return usage(stderr);
  }
  if (frames.size() != labels.size()) {
    std::fprintf(stderr, "hakobu calibrate: %zu --frame but %zu --labels: give them in pairs\n", frames.size(),
                 labels.size());
    return 2;
  }
  if (frames.empty() && samples.empty()) {
    std::fprintf(stderr, "hakobu calibrate: no examples: give --frame/--labels pairs or --samples\n");
    return 2;
  }
  if (holdout == 1) {
    std::fprintf(stderr, "hakobu calibrate: --holdout must be 0 (none) or at least 2, not 1 (nothing to learn from)\n");
    return 2;
  }
  auto table = std::make_unique<vision::ColorTable>();
  {
    std::FILE* f = std::fopen(col, "rb");
    if (!f) {
      std::fprintf(stderr, "hakobu calibrate: %s: cannot open\n", col);
      return 1;
    }
    std::vector<char> text(65536);
    const std::size_t n = std::fread(text.data(), 1, text.size(), f);
    std::fclose(f);
    vision::LoadError e;
    if (!table->parseCol(text.data(), n, col, e)) {
      std::fprintf(stderr, "hakobu calibrate: %s\n", e.text);
      return 1;
    }
  }
  std::vector<Example> ex;
  std::string err;
  for (std::size_t i = 0; i < frames.size(); ++i)
    if (!readLabelled(frames[i], labels[i], *table, ex, err)) {
      std::fprintf(stderr, "hakobu calibrate: %s\n", err.c_str());
      return 1;
    }
  for (const char* s : samples)
    if (!readSamples(s, *table, ex, err)) {
      std::fprintf(stderr, "hakobu calibrate: %s\n", err.c_str());
      return 1;
    }
  const int nc = table->numClasses();
  std::vector<std::uint32_t> per_class(nc, 0);
  for (const Example& e : ex) ++per_class[e.cls];
  if (ex.empty()) {
    std::fprintf(stderr, "hakobu calibrate: the labels hold no examples (all black?)\n");
    return 1;
  }

  // Votes per cell and class from the training examples.
  const std::size_t cells = vision::ColorTable::kCells;
  std::vector<std::uint32_t> votes(cells * nc, 0);
  std::size_t trained = 0;
  for (std::size_t i = 0; i < ex.size(); ++i) {
    if (holdout > 0 && i % static_cast<std::size_t>(holdout) == static_cast<std::size_t>(holdout) - 1) continue;
    const Example& e = ex[i];
    ++votes[vision::ColorTable::cellOf(e.y, e.u, e.v) * nc + e.cls];
    ++trained;
  }
  std::vector<std::int16_t> cls(cells, -1);
  for (std::size_t c = 0; c < cells; ++c) {
    std::uint32_t best = 0;
    for (int k = 0; k < nc; ++k)
      if (votes[c * nc + k] > best) {
        best = votes[c * nc + k];
        cls[c] = static_cast<std::int16_t>(k);
      }
  }
  // Grow into empty cells: majority of the labelled 6-neighbours, R rounds.
  for (int round = 0; round < fill; ++round) {
    std::vector<std::int16_t> next = cls;
    for (int y = 0; y < 16; ++y)
      for (int u = 0; u < 64; ++u)
        for (int v = 0; v < 64; ++v) {
          const std::size_t c = (std::size_t(y) << 12) | (std::size_t(u) << 6) | std::size_t(v);
          if (cls[c] >= 0) continue;
          int count[vision::ColorTable::kMaxClasses] = {};
          const int nb[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
          for (const auto& d : nb) {
            const int yy = y + d[0], uu = u + d[1], vv = v + d[2];
            if (yy < 0 || yy >= 16 || uu < 0 || uu >= 64 || vv < 0 || vv >= 64) continue;
            const int k = cls[(std::size_t(yy) << 12) | (std::size_t(uu) << 6) | std::size_t(vv)];
            if (k >= 0) ++count[k];
          }
          int best = -1, best_n = 0;
          for (int k = 0; k < nc; ++k)
            if (count[k] > best_n) {
              best_n = count[k];
              best = k;
            }
          next[c] = static_cast<std::int16_t>(best);
        }
    cls.swap(next);
  }
  for (std::size_t c = 0; c < cells; ++c) table->cells()[c] = static_cast<std::uint8_t>(cls[c] < 0 ? 0 : cls[c]);

  vision::LoadError e;
  if (!table->writeTm(out_tm, e) || (out_col && !table->writeCol(out_col, e))) {
    std::fprintf(stderr, "hakobu calibrate: %s\n", e.text);
    return 1;
  }

  // Held-out evaluation.
  std::printf("%zu examples, %zu trained on, %zu held out\n", ex.size(), trained, ex.size() - trained);
  if (holdout > 0 && ex.size() > trained) {
    std::vector<std::uint32_t> tp(nc, 0), fp(nc, 0), fn(nc, 0);
    for (std::size_t i = static_cast<std::size_t>(holdout) - 1; i < ex.size(); i += static_cast<std::size_t>(holdout)) {
      const Example& x = ex[i];
      const int got = table->lookup(x.y, x.u, x.v);
      if (got == x.cls) {
        ++tp[got];
      } else {
        ++fp[got];
        ++fn[x.cls];
      }
    }
    std::printf("%-14s %9s %9s %9s %9s\n", "class", "examples", "held out", "precision", "recall");
    for (int k = 0; k < nc; ++k) {
      const std::uint32_t held = tp[k] + fn[k];
      char prec[16] = "-", rec[16] = "-";
      if (tp[k] + fp[k] > 0) std::snprintf(prec, sizeof prec, "%.3f", double(tp[k]) / (tp[k] + fp[k]));
      if (held > 0) std::snprintf(rec, sizeof rec, "%.3f", double(tp[k]) / held);
      std::printf("%-14s %9u %9u %9s %9s\n", table->colorClass(k).name, per_class[k], held, prec, rec);
    }
  }
  for (int k = 1; k < nc; ++k)
    if (per_class[k] == 0)
      std::printf("note: class '%s' has no examples: nothing will classify as it\n", table->colorClass(k).name);
  std::printf("wrote %s%s%s\n", out_tm, out_col ? " and " : "", out_col ? out_col : "");
  return 0;
}
HAKOBU_COMMAND(calibrate, "learn a colour table (.tm) from labelled examples", runCalibrate);

// hakobu replay: run vision and cognition on a recorded log (or an image
// sequence directory), deterministically.
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "tools/cli/command.h"
#include "tools/replay/image_sequence.h"
#include "tools/replay/replay.h"

namespace {

void usage() {
  std::printf(
      "usage: hakobu replay LOG|DIR [--json] [--truth] [--frames-out DIR] [--target-spec FILE]\n"
      "                     [--tm FILE --col FILE]\n\n"
      "Runs the Vision and Cognition objects on the camera frames, sensor frames and\n"
      "odometry of a hakobu log (or of DIR: YUV-PNG frames and index.txt, as `hakobu log\n"
      "import` reads them), in record order with the records' own times.  Same log, same\n"
      "build: same output, byte for byte.\n\n"
      "  --json            one JSON object per camera frame: {\"frame\":N,\"t_ms\":T,\"lines\":[..],\n"
      "                    \"target\":null|{...}}, the target in the body frame of that frame\n"
      "  --truth           compare the model with the log's ground truth; print error statistics\n"
      "  --frames-out DIR  write each frame as PNG with its segments drawn (ends green when valid)\n"
      "  --target-spec F   the box's spec (default: the log's, else the standard box)\n"
      "  --tm/--col        colour table (default: the shared ERS-7 table)\n");
}

}  // namespace

static int runReplay(int argc, char** argv) {
  using namespace hakobu;
  if (cli::wantsHelp(argc, argv)) {
    usage();
    return 0;
  }
  std::string input, frames_out;
  bool json = false, truth = false;
  replay::ReplayOptions o;
  const char *frames_out_c = nullptr, *spec = nullptr, *tm = nullptr, *col = nullptr;
  std::vector<const char*> inputs;
  const cli::Option opts[] = {{"--json", nullptr, &json},           {"--truth", nullptr, &truth},
                              {"--frames-out", &frames_out_c, nullptr}, {"--target-spec", &spec, nullptr},
                              {"--tm", &tm, nullptr},               {"--col", &col, nullptr}};
  if (!cli::parseOptions("replay", argc, argv, opts, &inputs)) {
    std::fprintf(stderr, "(try hakobu replay --help)\n");
    return 2;
  }
  if (inputs.size() > 1) {
    std::fprintf(stderr, "hakobu replay: one LOG or DIR only ('%s' and '%s')\n", inputs[0], inputs[1]);
    return 2;
  }
  if (!inputs.empty()) input = inputs[0];
  if (frames_out_c) frames_out = frames_out_c;
  if (spec) o.target_spec_path = spec;
  if (tm) o.tm_path = tm;
  if (col) o.col_path = col;
  if (input.empty()) {
    std::fprintf(stderr, "hakobu replay: need a LOG or DIR (try --help)\n");
    return 2;
  }
  std::vector<std::uint8_t> bytes;
  std::string err;
  bool ok = replay::isDirectory(input) ? replay::importImageDir(input, &bytes, &err) : replay::readFile(input, &bytes, &err);
  if (!ok) {
    std::fprintf(stderr, "hakobu replay: %s\n", err.c_str());
    return 1;
  }
  if (!frames_out.empty()) {
    std::string mk = "mkdir -p '" + frames_out + "'";
    if (std::system(mk.c_str()) != 0) {
      std::fprintf(stderr, "hakobu replay: %s: cannot create\n", frames_out.c_str());
      return 1;
    }
  }
  try {
    replay::Replayer rp(bytes, o);
    replay::TruthStats stats;
    std::uint32_t with_target = 0, with_lines = 0;
    bool write_failed = false;
    std::uint32_t n = rp.run([&](const replay::FrameResult& r) {
      if (json) std::printf("%s\n", replay::frameJson(r, rp).c_str());
      if (truth) stats.add(r);
      with_target += r.has_target;
      with_lines += r.lines.num_segments > 0;
      if (!frames_out.empty() && !write_failed) {
        char name[64];
        std::snprintf(name, sizeof name, "/frame_%05u.png", r.index);
        std::string e;
        if (!replay::writeAnnotatedFrame(r, rp, frames_out + name, &e)) {
          std::fprintf(stderr, "hakobu replay: %s\n", e.c_str());
          write_failed = true;
        }
      }
    });
    if (!json) std::printf("%s: %u camera frames, %u with lines, %u with a box model\n", input.c_str(), n, with_lines, with_target);
    if (rp.logErrors()) std::fprintf(stderr, "hakobu replay: %s: %u damaged records skipped\n", input.c_str(), rp.logErrors());
    if (truth) std::fputs(stats.report().c_str(), json ? stderr : stdout);
    return write_failed ? 1 : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hakobu replay: %s\n", e.what());
    return 1;
  }
}

HAKOBU_COMMAND(replay, "run vision and cognition on a log or image sequence (deterministic)", runReplay);

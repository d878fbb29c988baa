// hakobu log import DIR OUT.hlog / hakobu log export LOG DIR: image
// sequences (YUV-PNG + index.txt) to and from hakobu logs.
#include <cstdio>
#include <string>
#include <vector>

#include "tools/cli/log_subcommands.h"
#include "tools/replay/image_sequence.h"

namespace {

int runImport(int argc, char** argv) {
  if (hakobu::cli::wantsHelp(argc, argv) || argc != 3) {
    std::printf("usage: hakobu log import DIR OUT.hlog\n\n"
                "DIR holds YUV-PNG frames and index.txt, one line per frame:\n"
                "  FILE<TAB>TIME_MS<TAB>TILT<TAB>PAN<TAB>NOD[<TAB>12 leg angles]\n"
                "(radians; legs LF, RF, LR, RR, each rotator, elevator, knee; default stance\n"
                "without them) and optionally odometry.txt (TIME_MS X_MM Y_MM THETA_RAD).\n");
    return argc == 3 || hakobu::cli::wantsHelp(argc, argv) ? 0 : 2;
  }
  std::vector<std::uint8_t> bytes;
  std::string err;
  if (!hakobu::replay::importImageDir(argv[1], &bytes, &err)) {
    std::fprintf(stderr, "hakobu log import: %s\n", err.c_str());
    return 1;
  }
  std::FILE* f = std::fopen(argv[2], "wb");
  if (!f || std::fwrite(bytes.data(), 1, bytes.size(), f) != bytes.size()) {
    std::fprintf(stderr, "hakobu log import: %s: cannot write\n", argv[2]);
    if (f) std::fclose(f);
    return 1;
  }
  std::fclose(f);
  std::printf("%s: %zu bytes\n", argv[2], bytes.size());
  return 0;
}

int runExport(int argc, char** argv) {
  if (hakobu::cli::wantsHelp(argc, argv) || argc != 3) {
    std::printf("usage: hakobu log export LOG DIR\n\n"
                "Writes the log's camera frames as DIR/frame_NNNNN.png (YUV-PNG), index.txt with\n"
                "the joint angles at each exposure and odometry.txt: `hakobu log import` and\n"
                "`hakobu replay DIR` read it back.\n");
    return argc == 3 || hakobu::cli::wantsHelp(argc, argv) ? 0 : 2;
  }
  std::vector<std::uint8_t> bytes;
  std::string err;
  if (!hakobu::replay::readFile(argv[1], &bytes, &err)) {
    std::fprintf(stderr, "hakobu log export: %s\n", err.c_str());
    return 1;
  }
  int n = hakobu::replay::exportImageDir(bytes, argv[1], argv[2], &err);
  if (n < 0) {
    std::fprintf(stderr, "hakobu log export: %s\n", err.c_str());
    return 1;
  }
  std::printf("%s: %d frames\n", argv[2], n);
  return 0;
}

}  // namespace

HAKOBU_LOG_SUBCOMMAND(import, "convert an image-sequence directory (YUV-PNG + index.txt) into a log", runImport);
HAKOBU_LOG_SUBCOMMAND(export, "write a log's camera frames as an image-sequence directory", runExport);

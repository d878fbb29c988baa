// hakobu log import DIR OUT.hlog / hakobu log export LOG DIR: image
// sequences (YUV-PNG + index.txt) to and from hakobu logs.
#include <cstdio>
#include <string>
#include <vector>

#include "tools/cli/command.h"
#include "tools/cli/log_subcommands.h"
#include "tools/replay/image_sequence.h"

namespace {

const char kImportUsage[] =
    "usage: hakobu log import DIR OUT.hlog\n\n"
    "DIR holds YUV-PNG frames and index.txt, one line per frame:\n"
    "  FILE<TAB>TIME_MS<TAB>TILT<TAB>PAN<TAB>NOD[<TAB>12 leg angles]\n"
    "(radians; legs LF, RF, LR, RR, each rotator, elevator, knee; default stance\n"
    "without them) and optionally odometry.txt (TIME_MS X_MM Y_MM THETA_RAD).\n";
const char kExportUsage[] =
    "usage: hakobu log export LOG DIR\n\n"
    "Writes the log's camera frames as DIR/frame_NNNNN.png (YUV-PNG), index.txt with\n"
    "the joint angles at each exposure and odometry.txt: `hakobu log import` and\n"
    "`hakobu replay DIR` read it back.\n";

// Exactly two positional arguments (no options): false, with the error and
// the usage on stderr, otherwise.
bool twoArguments(const char* command, const char* usage, const char* first, const char* second, int argc,
                  char** argv, std::vector<const char*>* args) {
  if (!hakobu::cli::parseOptions(command, argc, argv, nullptr, 0, args)) {
    std::fprintf(stderr, "%s", usage);
    return false;
  }
  if (args->size() != 2) {
    std::fprintf(stderr, "hakobu %s: needs %s and %s (%zu argument%s given)\n%s", command, first, second,
                 args->size(), args->size() == 1 ? "" : "s", usage);
    return false;
  }
  return true;
}

int runImport(int argc, char** argv) {
  if (hakobu::cli::wantsHelp(argc, argv)) {
    std::printf("%s", kImportUsage);
    return 0;
  }
  std::vector<const char*> args;
  if (!twoArguments("log import", kImportUsage, "DIR", "OUT.hlog", argc, argv, &args)) return 2;
  const char* dir = args[0];
  const char* out = args[1];
  std::vector<std::uint8_t> bytes;
  std::string err;
  if (!hakobu::replay::importImageDir(dir, &bytes, &err)) {
    std::fprintf(stderr, "hakobu log import: %s\n", err.c_str());
    return 1;
  }
  std::FILE* f = std::fopen(out, "wb");
  if (!f || std::fwrite(bytes.data(), 1, bytes.size(), f) != bytes.size()) {
    std::fprintf(stderr, "hakobu log import: %s: cannot write\n", out);
    if (f) std::fclose(f);
    return 1;
  }
  std::fclose(f);
  std::printf("%s: %zu bytes\n", out, bytes.size());
  return 0;
}

int runExport(int argc, char** argv) {
  if (hakobu::cli::wantsHelp(argc, argv)) {
    std::printf("%s", kExportUsage);
    return 0;
  }
  std::vector<const char*> args;
  if (!twoArguments("log export", kExportUsage, "LOG", "DIR", argc, argv, &args)) return 2;
  const char* log = args[0];
  const char* dir = args[1];
  std::vector<std::uint8_t> bytes;
  std::string err;
  if (!hakobu::replay::readFile(log, &bytes, &err)) {
    std::fprintf(stderr, "hakobu log export: %s\n", err.c_str());
    return 1;
  }
  int n = hakobu::replay::exportImageDir(bytes, log, dir, &err);
  if (n < 0) {
    std::fprintf(stderr, "hakobu log export: %s\n", err.c_str());
    return 1;
  }
  std::printf("%s: %d frames\n", dir, n);
  return 0;
}

}  // namespace

HAKOBU_LOG_SUBCOMMAND(import, "convert an image-sequence directory (YUV-PNG + index.txt) into a log", runImport);
HAKOBU_LOG_SUBCOMMAND(export, "write a log's camera frames as an image-sequence directory", runExport);

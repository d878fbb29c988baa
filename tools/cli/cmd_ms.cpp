// hakobu ms: the Memory Stick.  check a tree or image, flash a stick or
// image, make a blank image, write the WLAN settings.
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tools/cli/command.h"
#include "tools/ms/check.h"
#include "tools/ms/flash.h"
#include "tools/ms/image.h"
#include "tools/ms/stick.h"
#include "tools/ms/wlan.h"

namespace fs = std::filesystem;
using namespace hakobu::ms;

namespace {

const char kUsage[] =
    "usage: hakobu ms check DIR|IMAGE [--stubs FILE]... [--capacity MB]\n"
    "       hakobu ms flash --to MOUNTPOINT|IMAGE [--from DIR] [--system] [--force] [--recover]\n"
    "                       [--stubs FILE]...\n"
    "       hakobu ms image FILE [--size MB]\n"
    "       hakobu ms wlan --out FILE [--from FILE] [KEY=VALUE]...\n"
    "\n"
    "check   every name 8.3 upper case; OBJECT.CFG names existing files; CONNECT.CFG\n"
    "        pairs match the objects' stub.cfg (default: the source tree's); WLAN\n"
    "        settings valid; the tree fits the stick.  One line per problem\n"
    "        (FILE:LINE: message); exit status 1 when there is an error.  Missing\n"
    "        .BIN and system files (no OPEN-R SDK) are warnings.\n"
    "flash   writes the tree (default build/ms) to a mounted stick or a FAT image\n"
    "        (mtools): temporary names, read-back CRC-32 check, then renames; the\n"
    "        previous OPEN-R/MW is kept as OPEN-R/MW.OLD.  Keeps the stick's\n"
    "        OPEN-R/SYSTEM unless --system.  Refuses a tree with errors, a target\n"
    "        without an OPEN-R folder (--force overrides both) and short space.\n"
    "        --recover only finishes or cleans up an interrupted flash.\n"
    "image   a blank FAT12 image with 16 KB clusters like a Sony programming stick\n"
    "        (default 32 MB).\n"
    "wlan    writes WLANDFLT.TXT from a settings file and/or KEY=VALUE pairs\n"
    "        (HOSTNAME ESSID WEPENABLE WEPKEY APMODE CHANNEL USE_DHCP ETHER_IP\n"
    "        ETHER_NETMASK IP_GATEWAY DNS_SERVER_1 DNS_SERVER_2 DNS_DEFDNAME\n"
    "        SSDP_ENABLE), after validating them.\n";

int usageError(const std::string& m) {
  std::fprintf(stderr, "hakobu ms: %s\n(see hakobu ms --help)\n", m.c_str());
  return 2;
}

bool readText(const std::string& path, std::string* out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream s;
  s << in.rdbuf();
  *out = s.str();
  return true;
}

struct TempDir {
  std::string path;
  TempDir() {
    std::string t = (fs::temp_directory_path() / "hakobu-ms-XXXXXX").string();
    if (::mkdtemp(t.data())) path = t;
  }
  ~TempDir() {
    std::error_code ec;
    if (!path.empty()) fs::remove_all(path, ec);
  }
};

unsigned printDiags(const Diags& d, unsigned* warnings) {
  unsigned errors = 0;
  for (const Diag& x : d) {
    std::printf("%s\n", x.str().c_str());
    (x.warning ? *warnings : errors) += 1;
  }
  return errors;
}

// Checks a folder or an image; prints the problems; returns the error count
// (-1 when the target could not be read at all).
int checkTarget(const std::string& target, CheckOptions opt, unsigned* warnings) {
  Diags d;
  std::string err;
  if (isImageFile(target)) {
    auto stick = openStick(target, &err);
    if (!stick) {
      std::fprintf(stderr, "%s\n", err.c_str());
      return -1;
    }
    TempDir tmp;
    if (tmp.path.empty() || !stick->extract(tmp.path)) {
      std::fprintf(stderr, "%s\n", stick->error().c_str());
      return -1;
    }
    opt.capacity_bytes = stick->capacityBytes();
    opt.cluster_bytes = stick->clusterBytes();
    d = checkTree(tmp.path, opt);
  } else {
    d = checkTree(target, opt);
  }
  for (Diag& x : d)
    if (x.file == ".") x.file = target;
  return static_cast<int>(printDiags(d, warnings));
}

// Parses `hakobu ms SUB ...` (argv[1] is SUB) against opts; false after
// the error (named by the parser) and a pointer to --help.
bool parseSub(const char* command, int argc, char** argv, const hakobu::cli::Option* opts, std::size_t n,
              std::vector<const char*>* positional) {
  if (hakobu::cli::parseOptions(command, argc - 1, argv + 1, opts, n, positional)) return true;
  std::fprintf(stderr, "(see hakobu ms --help)\n");
  return false;
}

int runCheck(int argc, char** argv) {
  CheckOptions opt;
  std::string target;
  std::vector<const char*> stubs, targets;
  const char* capacity = nullptr;
  const hakobu::cli::Option opts[] = {{"--stubs", nullptr, nullptr, &stubs}, {"--capacity", &capacity, nullptr}};
  if (!parseSub("ms check", argc, argv, opts, 2, &targets)) return 2;
  if (targets.size() > 1) return usageError("check: one tree or image only ('" + std::string(targets[0]) + "' and '" +
                                            targets[1] + "')");
  if (!targets.empty()) target = targets[0];
  const bool stubs_given = !stubs.empty();
  if (stubs_given) opt.stub_files.assign(stubs.begin(), stubs.end());
  if (capacity) {
    long long mb = 0;
    if (!hakobu::cli::parseInteger("ms check", "--capacity", capacity, 1, 1 << 20, &mb)) return 2;
    opt.capacity_bytes = static_cast<std::uint64_t>(mb) << 20;
  }
  if (target.empty()) return usageError("check: which tree or image?");
  if (!stubs_given) opt.stub_files = defaultStubFiles(HAKOBU_SOURCE_DIR);
  unsigned warnings = 0;
  const int errors = checkTarget(target, opt, &warnings);
  if (errors < 0) return 1;
  std::fprintf(stderr, "ms check: %s: %d error%s, %u warning%s\n", target.c_str(), errors, errors == 1 ? "" : "s",
               warnings, warnings == 1 ? "" : "s");
  return errors ? 1 : 0;
}

int runFlash(int argc, char** argv) {
  std::string to, from = "build/ms";
  FlashOptions opt;
  bool recover_only = false;
  CheckOptions copt;
  std::vector<const char*> stubs;
  const char *to_c = nullptr, *from_c = nullptr;
  const hakobu::cli::Option opts[] = {{"--stubs", nullptr, nullptr, &stubs}, {"--to", &to_c, nullptr},
                                      {"--from", &from_c, nullptr},           {"--system", nullptr, &opt.replace_system},
                                      {"--force", nullptr, &opt.force},       {"--recover", nullptr, &recover_only}};
  if (!parseSub("ms flash", argc, argv, opts, 6, nullptr)) return 2;
  copt.stub_files.assign(stubs.begin(), stubs.end());
  if (to_c) to = to_c;
  if (from_c) from = from_c;
  if (to.empty()) return usageError("flash: --to MOUNTPOINT|IMAGE is required");
  std::string err;
  auto stick = openStick(to, &err);
  if (!stick) {
    std::fprintf(stderr, "ms flash: %s\n", err.c_str());
    return 1;
  }
  if (recover_only) {
    std::vector<std::string> done;
    if (!recoverStick(*stick, {"OPEN-R/SYSTEM/CONF/WLANDFLT.TXT", "OPEN-R/SYSTEM/CONF/WLANCONF.TXT"}, &done, &err)) {
      std::fprintf(stderr, "ms flash: %s\n", err.c_str());
      return 1;
    }
    for (const auto& l : done) std::printf("%s\n", l.c_str());
    std::printf("ms flash: %s: %s\n", to.c_str(), done.empty() ? "nothing to recover" : "recovered");
    return 0;
  }
  // The tree must pass the check (unless forced).
  if (copt.stub_files.empty()) copt.stub_files = defaultStubFiles(HAKOBU_SOURCE_DIR);
  unsigned warnings = 0;
  const int errors = checkTarget(from, copt, &warnings);
  if (errors != 0 && !opt.force) {
    std::fprintf(stderr, "ms flash: %s has %d error%s (above); nothing written (--force writes it anyway)\n",
                 from.c_str(), errors, errors == 1 ? "" : "s");
    return 1;
  }
  // HAKOBU_MS_FAIL_AFTER=N simulates a cut after the Nth change (tests).
  long fail_after = -1;
  if (const char* f = std::getenv("HAKOBU_MS_FAIL_AFTER")) fail_after = std::strtol(f, nullptr, 10);
  opt.on_step = [fail_after](unsigned step, const std::string& what) {
    if (fail_after >= 0 && static_cast<long>(step) == fail_after) {
      std::fprintf(stderr, "ms flash: simulated interruption after step %u (%s)\n", step, what.c_str());
      std::_Exit(75);
    }
  };
  opt.log = [](const std::string& l) { std::printf("%s\n", l.c_str()); };
  const FlashResult r = flashTree(from, *stick, opt);
  if (!r.ok) {
    std::fprintf(stderr, "ms flash: %s\n", r.error.c_str());
    return 1;
  }
  std::printf("ms flash: %s -> %s: %u files (%llu KB) written and verified, %u steps\n", from.c_str(), to.c_str(),
              r.files, static_cast<unsigned long long>(r.bytes / 1024), r.steps);
  return 0;
}

int runImage(int argc, char** argv) {
  std::string file;
  std::uint64_t mb = kStickBytes >> 20;
  const char* size = nullptr;
  std::vector<const char*> files;
  const hakobu::cli::Option opts[] = {{"--size", &size, nullptr}};
  if (!parseSub("ms image", argc, argv, opts, 1, &files)) return 2;
  if (files.size() > 1)
    return usageError("image: one file only ('" + std::string(files[0]) + "' and '" + files[1] + "')");
  if (!files.empty()) file = files[0];
  if (size) {
    long long v = 0;
    if (!hakobu::cli::parseInteger("ms image", "--size", size, 1, 1 << 20, &v)) return 2;
    mb = static_cast<std::uint64_t>(v);
  }
  if (file.empty()) return usageError("image: which file?");
  std::error_code ec;
  if (fs::path(file).has_parent_path()) fs::create_directories(fs::path(file).parent_path(), ec);
  std::string err;
  if (!makeBlankImage(file, mb << 20, &err)) {
    std::fprintf(stderr, "ms image: %s\n", err.c_str());
    return 1;
  }
  std::printf("ms image: %s: blank %llu MB FAT12 stick, 16 KB clusters, empty OPEN-R folder\n", file.c_str(),
              static_cast<unsigned long long>(mb));
  return 0;
}

int runWlan(int argc, char** argv) {
  std::string out, from;
  std::vector<std::pair<std::string, std::string>> pairs;
  const char *out_c = nullptr, *from_c = nullptr;
  std::vector<const char*> settings;
  const hakobu::cli::Option opts[] = {{"--out", &out_c, nullptr}, {"--from", &from_c, nullptr}};
  if (!parseSub("ms wlan", argc, argv, opts, 2, &settings)) return 2;
  if (out_c) out = out_c;
  if (from_c) from = from_c;
  for (const char* kv : settings) {
    const std::string a = kv;
    if (a.find('=') == std::string::npos || a[0] == '=')
      return usageError("wlan: '" + a + "' is not a setting (KEY=VALUE)");
    pairs.emplace_back(a.substr(0, a.find('=')), a.substr(a.find('=') + 1));
  }
  if (out.empty()) return usageError("wlan: --out FILE is required");
  WlanSettings s;
  Diags d;
  if (!from.empty()) {
    std::string text;
    if (!readText(from, &text)) {
      std::fprintf(stderr, "%s: cannot read\n", from.c_str());
      return 1;
    }
    parseWlan(text, from, &s, &d);
  }
  for (const auto& kv : pairs) s.set(kv.first, kv.second);
  if (!pairs.empty()) {
    Diags v;
    validateWlan(s, from.empty() ? "settings" : from, &v);
    d = v;   // the final settings decide (pairs may fix the file's values)
  }
  unsigned warnings = 0;
  if (printDiags(d, &warnings) != 0) {
    std::fprintf(stderr, "ms wlan: invalid settings; %s not written\n", out.c_str());
    return 1;
  }
  std::ofstream f(out, std::ios::binary | std::ios::trunc);
  f << renderWlan(s);
  if (!f) {
    std::fprintf(stderr, "%s: cannot write\n", out.c_str());
    return 1;
  }
  return 0;
}

int runMs(int argc, char** argv) {
  if (argc < 2 || hakobu::cli::wantsHelp(argc, argv)) {
    std::printf("%s", kUsage);
    return argc < 2 ? 2 : 0;
  }
  const std::string sub = argv[1];
  if (sub == "check") return runCheck(argc, argv);
  if (sub == "flash") return runFlash(argc, argv);
  if (sub == "image") return runImage(argc, argv);
  if (sub == "wlan") return runWlan(argc, argv);
  return usageError("'" + sub + "' is not an ms command");
}

}  // namespace

HAKOBU_COMMAND(ms, "Memory Stick: check, flash, image, wlan", runMs);

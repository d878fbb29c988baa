// hakobu log: read and check logs (firmware/log).  `info` lives here; other
// files add subcommands through log_subcommands.h.
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

#include "firmware/log/records.h"
#include "firmware/log/summary.h"
#include "tools/cli/command.h"
#include "tools/cli/log_subcommands.h"

namespace hakobu::cli {

static LogSubcommand* g_log_subcommands = nullptr;

bool registerLogSubcommand(LogSubcommand* s) {
  LogSubcommand** at = &g_log_subcommands;
  while (*at && std::strcmp((*at)->name, s->name) < 0) at = &(*at)->next;
  s->next = *at;
  *at = s;
  return true;
}

}  // namespace hakobu::cli

namespace {

using namespace hakobu;

// A whole file mapped read-only (logs with camera frames are large).
class MappedFile {
 public:
  explicit MappedFile(const char* path) {
    int fd = ::open(path, O_RDONLY);
    if (fd < 0) {
      error_ = errno;
      return;
    }
    struct stat st;
    if (::fstat(fd, &st) != 0) {
      error_ = errno;
    } else if (!S_ISREG(st.st_mode)) {
      error_ = EISDIR;
    } else if (st.st_size > 0) {
      void* p = ::mmap(nullptr, static_cast<std::size_t>(st.st_size), PROT_READ, MAP_PRIVATE, fd, 0);
      if (p == MAP_FAILED) {
        error_ = errno;
      } else {
        data_ = static_cast<const std::uint8_t*>(p);
        size_ = static_cast<std::size_t>(st.st_size);
      }
    }
    ::close(fd);
  }
  ~MappedFile() {
    if (data_) ::munmap(const_cast<std::uint8_t*>(data_), size_);
  }
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  int error() const { return error_; }
  const std::uint8_t* data() const { return data_; }
  std::size_t size() const { return size_; }

 private:
  const std::uint8_t* data_ = nullptr;
  std::size_t size_ = 0;
  int error_ = 0;
};

void infoUsage(std::FILE* out) {
  std::fprintf(out,
               "usage: hakobu log info [--strict] [--errors N] FILE\n"
               "\n"
               "Summarises a hakobu log: duration, records per type, camera and sensor\n"
               "frames, and every corrupt or truncated record with its byte offset.\n"
               "  --strict    exit with status 1 when the log has errors\n"
               "  --errors N  list at most N errors (default 20; all are counted)\n");
}

void printInfo(const char* path, const log::LogSummary& s, std::size_t size, std::size_t max_errors) {
  std::printf("%s: %zu bytes, ", path, size);
  if (s.header_valid)
    std::printf("hakobu log format %u, %zu record types\n", s.format_version, s.num_types);
  else
    std::printf("no valid header (read with this build's %zu record types)\n", s.num_types);
  if (s.records) {
    const double span = static_cast<double>(s.last_us - s.first_us) / 1e6;
    std::printf("duration: %.6f s (timestamps %.6f s .. %.6f s)\n", span, s.first_us / 1e6, s.last_us / 1e6);
  } else {
    std::printf("duration: no records\n");
  }
  const std::uint64_t camera = s.countOf(msg::RecordId<msg::CameraFrame>::kValue);
  const std::uint64_t sensor = s.countOf(msg::RecordId<msg::SensorFrame>::kValue);
  std::printf("frames: %llu camera, %llu sensor\n", static_cast<unsigned long long>(camera),
              static_cast<unsigned long long>(sensor));
  std::printf("records: %llu good, %llu errors, %llu bytes skipped", static_cast<unsigned long long>(s.records),
              static_cast<unsigned long long>(s.errors), static_cast<unsigned long long>(s.skipped_bytes));
  if (s.backwards) std::printf(", %llu timestamps go backwards", static_cast<unsigned long long>(s.backwards));
  std::printf("\n\n  %4s  %-22s %7s %8s %10s\n", "id", "type", "version", "size", "records");
  for (std::size_t i = 0; i < s.num_types; ++i) {
    const log::RecordType& t = s.types[i];
    std::printf("  %4u  %-22s %7u %7u%s %10llu\n", t.id, t.name, t.version, t.size,
                (t.flags & log::RecordType::kVariableSize) ? "*" : " ", static_cast<unsigned long long>(s.count[i]));
  }
  std::printf("  (* variable size: the maximum)\n");
  if (s.errors) {
    std::printf("\nerrors:\n");
    std::size_t shown = s.kept_errors < max_errors ? s.kept_errors : max_errors;
    for (std::size_t i = 0; i < shown; ++i) {
      const log::LogError& e = s.error_list[i];
      std::printf("  %s: offset %zu: %s", path, e.offset, log::describe(e.problem));
      if (e.skipped) std::printf(", %zu bytes skipped", e.skipped);
      std::printf("\n");
    }
    if (s.errors > shown)
      std::printf("  ... %llu more\n", static_cast<unsigned long long>(s.errors - shown));
  }
}

int runInfo(int argc, char** argv) {
  if (cli::wantsHelp(argc, argv)) {
    infoUsage(stdout);
    return 0;
  }
  bool strict = false;
  const char* errors_text = nullptr;
  std::vector<const char*> files;
  const cli::Option opts[] = {{"--strict", nullptr, &strict}, {"--errors", &errors_text, nullptr}};
  if (!cli::parseOptions("log info", argc, argv, opts, &files)) return 2;
  long long max_errors = 20;
  if (errors_text && !cli::parseInteger("log info", "--errors", errors_text, 0, 1000000000, &max_errors)) return 2;
  if (files.size() > 1) {
    std::fprintf(stderr, "hakobu log info: one FILE only ('%s' and '%s')\n", files[0], files[1]);
    return 2;
  }
  if (files.empty()) {
    infoUsage(stderr);
    return 2;
  }
  const char* path = files[0];
  MappedFile f(path);
  if (f.error()) {
    std::fprintf(stderr, "hakobu log info: cannot read '%s': %s\n", path, std::strerror(f.error()));
    return 1;
  }
  auto s = std::make_unique<log::LogSummary>();
  log::summarize(f.data(), f.size(), s.get());
  printInfo(path, *s, f.size(), static_cast<std::size_t>(max_errors));
  return strict && s->errors ? 1 : 0;
}

void logUsage(std::FILE* out) {
  std::fprintf(out, "usage: hakobu log SUBCOMMAND [ARGS]\n\nRead, check and convert hakobu logs.\n\nsubcommands:\n");
  for (cli::LogSubcommand* s = cli::g_log_subcommands; s; s = s->next)
    std::fprintf(out, "  %-8s %s\n", s->name, s->summary);
  std::fprintf(out, "\n`hakobu log SUBCOMMAND --help` describes each.\n");
}

int runLog(int argc, char** argv) {
  if (argc < 2) {
    logUsage(stderr);
    return 2;
  }
  if (std::strcmp(argv[1], "-h") == 0 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "help") == 0) {
    logUsage(stdout);
    return 0;
  }
  for (cli::LogSubcommand* s = cli::g_log_subcommands; s; s = s->next)
    if (std::strcmp(s->name, argv[1]) == 0) return s->run(argc - 1, argv + 1);
  std::fprintf(stderr, "hakobu log: '%s' is not a log subcommand; see 'hakobu log --help'\n", argv[1]);
  return 2;
}

}  // namespace

HAKOBU_COMMAND(log, "read and check logs (info; see hakobu log --help)", runLog);
HAKOBU_LOG_SUBCOMMAND(info, "summary: duration, records per type, frames, errors with offsets", runInfo);

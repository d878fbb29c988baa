#include "tools/ms/image.h"

#include <filesystem>
#include <fstream>

#include "tools/ms/check.h"
#include "tools/ms/stick.h"

namespace fs = std::filesystem;

namespace hakobu::ms {

bool makeBlankImage(const std::string& path, std::uint64_t bytes, std::string* error) {
  constexpr std::uint64_t kTrackBytes = 2 * 32 * 512;   // 2 heads x 32 sectors
  if (bytes < (1u << 20) || bytes > (2048ull << 20) || bytes % kTrackBytes != 0) {
    *error = path + ": size must be 1..2048 MB in whole 32 KB tracks";
    return false;
  }
  std::error_code ec;
  std::string out;
  if (fs::exists(path, ec)) {
    if (!fs::is_regular_file(path, ec) || runProgram({"minfo", "-i", path, "::"}, &out) != 0) {
      *error = path + ": exists and is not a FAT image; not replacing it";
      return false;
    }
  }
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) {
      *error = path + ": cannot create";
      return false;
    }
  }
  fs::resize_file(tmp, bytes, ec);
  if (ec) {
    *error = path + ": cannot size to " + std::to_string(bytes >> 20) + " MB: " + ec.message();
    fs::remove(tmp, ec);
    return false;
  }
  const std::string clusters = std::to_string(kClusterBytes / 512);
  const std::string cylinders = std::to_string(bytes / kTrackBytes);
  int rc = runProgram({"mformat", "-i", tmp, "-c", clusters, "-h", "2", "-s", "32", "-t", cylinders, "-v",
                       "OPEN-R", "::"},
                      &out);
  if (rc == 0) rc = runProgram({"mmd", "-i", tmp, "::/OPEN-R"}, &out);
  if (rc != 0) {
    *error = path + ": " + (rc == 127 ? std::string("mtools is not installed (tools/deps.sh)") : out);
    fs::remove(tmp, ec);
    return false;
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    *error = path + ": " + ec.message();
    return false;
  }
  return true;
}

}  // namespace hakobu::ms

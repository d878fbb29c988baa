// The regression corpus: small logs, damaged ones and fuzzer finds, in
// host-tests/data/log-corpus/.  EXPECTED there lists, per file, the good
// records and the errors the reader must report; every other file must only
// be read without crashing, with records and errors tiling the file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "firmware/log/summary.h"

using namespace hakobu;
namespace fs = std::filesystem;

namespace {

const fs::path kCorpus = fs::path(HAKOBU_TEST_DATA) / "log-corpus";

std::vector<std::uint8_t> readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), {});
}

}  // namespace

TEST(LogCorpus, EveryFileIsReadSafelyAndMatchesItsExpectation) {
  ASSERT_TRUE(fs::is_directory(kCorpus)) << kCorpus;
  std::map<std::string, std::pair<std::uint64_t, std::uint64_t>> expected;
  std::ifstream list(kCorpus / "EXPECTED");
  ASSERT_TRUE(list) << "missing " << (kCorpus / "EXPECTED");
  std::string line;
  while (std::getline(list, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream f(line);
    std::string name;
    std::uint64_t records = 0, errors = 0;
    ASSERT_TRUE(f >> name >> records >> errors) << "EXPECTED: bad line '" << line << "'";
    expected[name] = {records, errors};
  }
  std::size_t files = 0, checked = 0;
  for (const auto& entry : fs::directory_iterator(kCorpus)) {
    if (!entry.is_regular_file() || entry.path().filename() == "EXPECTED") continue;
    std::vector<std::uint8_t> b = readFile(entry.path());
    log::LogSummary s;
    log::summarize(b.data(), b.size(), &s);
    const std::string name = entry.path().filename().string();
    EXPECT_TRUE(s.tiles) << name;
    EXPECT_EQ(s.header_bytes + s.record_bytes + s.skipped_bytes, b.size()) << name;
    ++files;
    auto it = expected.find(name);
    if (it != expected.end()) {
      EXPECT_EQ(s.records, it->second.first) << name;
      EXPECT_EQ(s.errors, it->second.second) << name;
      ++checked;
    }
  }
  EXPECT_EQ(checked, expected.size()) << "a file listed in EXPECTED is missing";
  EXPECT_GE(files, 5u);
}

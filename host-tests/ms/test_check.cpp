// hakobu ms check: a good tree passes; each kind of fault is caught, on
// its own line, naming the file (and line).
#include <gtest/gtest.h>

#include <functional>

#include "host-tests/ms/ms_fixture.h"
#include "tools/ms/check.h"

namespace hakobu::ms {
namespace {

using namespace testing;

class CheckTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root = freshDir(std::string("check-") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    writeGoodTree(root / "tree");
    opt.stub_files = planStubs(root / "stubs");
  }
  Diags check() { return checkTree((root / "tree").string(), opt); }
  static std::string all(const Diags& d) {
    std::string s;
    for (const auto& x : d) s += x.str() + "\n";
    return s;
  }
  fs::path tree() const { return root / "tree"; }
  fs::path root;
  CheckOptions opt;
};

TEST_F(CheckTest, GoodTreeWithoutTheSdkPassesWithWarningsOnly) {
  const Diags d = check();
  EXPECT_FALSE(hasErrors(d)) << all(d);
  // Four .BIN files and the system files are missing: warnings.
  unsigned bin_warnings = 0, system_warnings = 0;
  for (const auto& x : d) {
    EXPECT_TRUE(x.warning);
    bin_warnings += x.message.find(".BIN is not in the tree") != std::string::npos;
    system_warnings += x.file == "OPEN-R/SYSTEM/OBJS";
  }
  EXPECT_EQ(bin_warnings, 4u);
  EXPECT_EQ(system_warnings, 1u);
}

TEST_F(CheckTest, TreeWithItsBinariesHasNoBinWarnings) {
  for (const char* b : {"VISION", "COGNIT", "LOCOMO", "CONSOLE"})
    writeFile(tree() / "OPEN-R/MW/OBJS" / (std::string(b) + ".BIN"), "\x7f" "ELF");
  const Diags d = check();
  EXPECT_FALSE(hasErrors(d)) << all(d);
  for (const auto& x : d) EXPECT_EQ(x.message.find(".BIN"), std::string::npos) << x.str();
}

struct Fault {
  const char* name;
  std::function<void(const fs::path& tree)> apply;
  const char* file;       // expected file of an error
  unsigned line;          // expected line (0: whole file)
  const char* says;
};
// Readable test parameters (gtest prints unknown structs as raw bytes).
static void PrintTo(const Fault& c, std::ostream* os) { *os << c.name; }

class CheckFault : public CheckTest, public ::testing::WithParamInterface<Fault> {};

TEST_P(CheckFault, IsReportedAsOneErrorLine) {
  GetParam().apply(tree());
  const Diags d = check();
  ASSERT_TRUE(hasErrors(d)) << GetParam().name;
  bool found = false;
  for (const auto& x : d)
    if (!x.warning && x.file == GetParam().file && x.line == GetParam().line &&
        x.message.find(GetParam().says) != std::string::npos)
      found = true;
  EXPECT_TRUE(found) << GetParam().name << ": wanted " << GetParam().file << ":" << GetParam().line << ": ..."
                     << GetParam().says << "\ngot:\n" << all(d);
  for (const auto& x : d) EXPECT_EQ(x.str().find('\n'), std::string::npos);
}

void replaceIn(const fs::path& p, const std::string& from, const std::string& to) {
  std::string t = readFile(p);
  const std::size_t at = t.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  t.replace(at, from.size(), to);
  writeFile(p, t);
}

const fs::path kConnect = "OPEN-R/MW/CONF/CONNECT.CFG";
const fs::path kObject = "OPEN-R/MW/CONF/OBJECT.CFG";
const fs::path kWlan = "OPEN-R/SYSTEM/CONF/WLANDFLT.TXT";

INSTANTIATE_TEST_SUITE_P(
    Kinds, CheckFault,
    ::testing::Values(
        Fault{"lower_case_file", [](const fs::path& t) { writeFile(t / "OPEN-R/MW/DATA/params.cfg", "x"); },
              "OPEN-R/MW/DATA/params.cfg", 0, "is not upper case"},
        Fault{"long_folder_name", [](const fs::path& t) { writeFile(t / "OPEN-R/MW/PARAMETERS/A.CFG", "x"); },
              "OPEN-R/MW/PARAMETERS", 0, "longer than 8"},
        Fault{"long_extension", [](const fs::path& t) { writeFile(t / "OPEN-R/MW/DATA/TABLE.COLS", "x"); },
              "OPEN-R/MW/DATA/TABLE.COLS", 0, "extension longer than 3"},
        Fault{"object_cfg_missing",
              [](const fs::path& t) { fs::remove(t / kObject); }, kObject.c_str(), 0, "missing"},
        Fault{"object_cfg_names_missing_bin",
              [](const fs::path& t) {
                for (const char* b : {"VISION", "COGNIT", "LOCOMO"})
                  writeFile(t / "OPEN-R/MW/OBJS" / (std::string(b) + ".BIN"), "bin");
              },
              kObject.c_str(), 4, "/MS/OPEN-R/MW/OBJS/CONSOLE.BIN does not exist"},
        Fault{"object_cfg_bad_line",
              [](const fs::path& t) { replaceIn(t / kObject, "/MS/OPEN-R/MW/OBJS/LOCOMO.BIN", "/MS/open-r/mw/objs/locomo.bin"); },
              kObject.c_str(), 3, ""},
        Fault{"connect_cfg_missing", [](const fs::path& t) { fs::remove(t / kConnect); }, kConnect.c_str(), 0,
              "missing"},
        Fault{"connect_undeclared_observer_port",
              [](const fs::path& t) { replaceIn(t / kConnect, "Console.Lines.LineSet.O", "Console.Segments.LineSet.O"); },
              kConnect.c_str(), 8, "Console has no observer 'Segments'"},
        Fault{"connect_undeclared_subject_port",
              [](const fs::path& t) { replaceIn(t / kConnect, "Console.Request.PilotRequest.S", "Console.Ask.PilotRequest.S"); },
              kConnect.c_str(), 15, "Console has no subject 'Ask'"},
        Fault{"connect_type_differs_from_stub",
              [](const fs::path& t) {
                replaceIn(t / kConnect, "Cognition.Event.PilotEvent.S            Console.Event.PilotEvent.O",
                          "Cognition.Event.PilotRequest.S Console.Event.PilotRequest.O");
              },
              kConnect.c_str(), 14, "carries PilotEvent"},
        Fault{"connect_subject_observer_types_differ",
              [](const fs::path& t) { replaceIn(t / kConnect, "Console.Target.TargetModel.O", "Console.Target.LineSet.O"); },
              kConnect.c_str(), 13, "type mismatch"},
        Fault{"connect_unknown_object",
              [](const fs::path& t) { replaceIn(t / kConnect, "Console.Lines.LineSet.O", "Viewer.Lines.LineSet.O"); },
              kConnect.c_str(), 8, "no stub.cfg declares object 'Viewer'"},
        Fault{"wlan_hostname_too_long",
              [](const fs::path& t) { replaceIn(t / kWlan, "HOSTNAME=AIBO7", "HOSTNAME=AIBOROBOT7"); },
              kWlan.c_str(), 1, "HOSTNAME"},
        Fault{"wlan_wep_key_length",
              [](const fs::path& t) { replaceIn(t / kWlan, "WEPENABLE=0", "WEPENABLE=1\r\nWEPKEY=ABCDEF"); },
              kWlan.c_str(), 4, "5 or 13 characters"},
        Fault{"wlan_apmode", [](const fs::path& t) { replaceIn(t / kWlan, "APMODE=1", "APMODE=7"); }, kWlan.c_str(),
              4, "APMODE"},
        Fault{"wlan_ip", [](const fs::path& t) { replaceIn(t / kWlan, "ETHER_IP=192.168.1.50", "ETHER_IP=192.168.1.500"); },
              kWlan.c_str(), 7, "not an IPv4"},
        Fault{"does_not_fit",
              [](const fs::path& t) {
                writeFile(t / "OPEN-R/MW/DATA/BIG.DAT", "");
                fs::resize_file(t / "OPEN-R/MW/DATA/BIG.DAT", 33u << 20);   // sparse
              },
              ".", 0, "a 32 MB stick holds"},
        Fault{"interrupted_flash",
              [](const fs::path& t) { fs::rename(t / "OPEN-R/MW", t / "OPEN-R/MW.NEW"); }, "OPEN-R/MW", 0,
              "a flash was interrupted"}),
    [](const ::testing::TestParamInfo<Fault>& i) { return std::string(i.param.name); });

TEST_F(CheckTest, NoOpenRFolderIsOneError) {
  fs::remove_all(tree() / "OPEN-R");
  fs::create_directories(tree() / "DCIM");
  const Diags d = check();
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].str(), "OPEN-R: missing: an AIBO stick holds an OPEN-R folder at its root");
}

TEST_F(CheckTest, MissingNetworkSettingsAreAWarning) {
  fs::remove(tree() / kWlan);
  const Diags d = check();
  EXPECT_FALSE(hasErrors(d)) << all(d);
  EXPECT_NE(all(d).find("WLANDFLT.TXT: warning: missing"), std::string::npos);
}

TEST_F(CheckTest, LeftoverTempFolderIsAWarning) {
  writeFile(tree() / "OPEN-R/MW.TMP/CONF/OBJECT.CFG", "half");
  const Diags d = check();
  EXPECT_FALSE(hasErrors(d)) << all(d);
  EXPECT_NE(all(d).find("OPEN-R/MW.TMP: warning: left by an interrupted flash"), std::string::npos);
}

TEST(CheckSource, TheRepositoryStubsMatchItsConnectCfgOnceEveryObjectHasOne) {
  const auto stubs = defaultStubFiles(HAKOBU_SOURCE_DIR);
  std::string names;
  for (const auto& s : stubs) names += s + " ";
  for (const char* o : {"vision", "cognition", "locomotion", "console"})
    if (names.find(std::string("firmware/") + o + "/stub.cfg") == std::string::npos)
      GTEST_SKIP() << "firmware/" << o << "/stub.cfg does not exist yet";
  const fs::path root = freshDir("source-stubs");
  writeGoodTree(root);
  CheckOptions opt;
  opt.stub_files = stubs;
  const Diags d = checkTree(root.string(), opt);
  std::string all;
  for (const auto& x : d) all += x.str() + "\n";
  EXPECT_FALSE(hasErrors(d)) << all;
}

TEST(UsableBytes, MatchesWhatMformatLeavesOnA32MbStick) {
  // mformat -c 32 -h 2 -s 32 -t 1024: 2046 clusters of 16 KB.
  EXPECT_EQ(usableBytes(32u << 20, 16384), 2046ull * 16384);
}

}  // namespace
}  // namespace hakobu::ms

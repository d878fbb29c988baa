// `hakobu ms` and `make ms` (tools/make-ms.sh) end to end, as a person runs them.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <memory>

#include "host-tests/ms/ms_fixture.h"
#include "tools/ms/stick.h"
#include "vision/color_table.h"

namespace hakobu::ms {
namespace {

using namespace testing;

struct Ran {
  int status;
  std::string out;
};

Ran hakobu(const std::vector<std::string>& args, const std::string& env = "") {
  std::string cmd = env + " " + HAKOBU_CLI;
  for (const auto& a : args) cmd += " '" + a + "'";
  static int calls = 0;
  const fs::path log = fs::path(::testing::TempDir()) /
                       ("hakobu-ms-cli-" + std::to_string(::getpid()) + "-" + std::to_string(++calls) + ".out");
  const int rc = std::system((cmd + " > " + log.string() + " 2>&1").c_str());
  return Ran{WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, readFile(log)};
}

std::vector<std::string> withStubs(std::vector<std::string> args, const std::vector<std::string>& stubs) {
  for (const auto& s : stubs) {
    args.push_back("--stubs");
    args.push_back(s);
  }
  return args;
}

bool haveMtools() { return runProgram({"mformat", "--version"}, nullptr) == 0; }

TEST(MsCli, CheckPrintsOneLinePerProblemAndFails) {
  const fs::path d = freshDir("cli-check");
  writeGoodTree(d / "tree");
  const auto stubs = planStubs(d / "stubs");
  Ran r = hakobu(withStubs({"ms", "check", (d / "tree").string()}, stubs));
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("OPEN-R/MW/CONF/OBJECT.CFG:1: warning: /MS/OPEN-R/MW/OBJS/VISION.BIN"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("0 errors, 6 warnings"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("OPEN-R/MW/DATA: warning: no COLOR.TM / COLOR.COL"), std::string::npos) << r.out;
  writeFile(d / "tree/OPEN-R/SYSTEM/CONF/WLANDFLT.TXT", "ESSID=x\nAPMODE=9\n");
  r = hakobu(withStubs({"ms", "check", (d / "tree").string()}, stubs));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("OPEN-R/SYSTEM/CONF/WLANDFLT.TXT:2: APMODE must be 0 (ad hoc), 1 (access point) or 2 (auto), not '9'\n"),
            std::string::npos)
      << r.out;
}

TEST(MsCli, CheckReadsTheConfigurationAsTheObjectsDoAtStartUp) {
  const fs::path d = freshDir("cli-data");
  writeGoodTree(d / "tree");
  const auto stubs = planStubs(d / "stubs");
  const fs::path data = d / "tree/OPEN-R/MW/DATA";
  auto table = std::make_unique<vision::ColorTable>();
  vision::ColorClass cls[4] = {};
  const char* names[4] = {"unclassified", "pink", "blue", "yellow"};
  for (int i = 0; i < 4; ++i) std::snprintf(cls[i].name, sizeof cls[i].name, "%s", names[i]);
  ASSERT_TRUE(table->setClasses(cls, 4));
  vision::LoadError e;
  ASSERT_TRUE(table->writeTm((data / "COLOR.TM").string().c_str(), e)) << e.text;
  ASSERT_TRUE(table->writeCol((data / "COLOR.COL").string().c_str(), e)) << e.text;
  Ran r = hakobu(withStubs({"ms", "check", (d / "tree").string()}, stubs));
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(r.out.find("OPEN-R/MW/DATA"), std::string::npos) << r.out;
  // A landmark colour the table does not have: named by file and line, and the check fails.
  writeFile(data / "LANDMARK.CFG", "line pink 0 0 1000 0\nline orange 0 500 1000 500\n");
  r = hakobu(withStubs({"ms", "check", (d / "tree").string()}, stubs));
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("OPEN-R/MW/DATA: Cognition: OPEN-R/MW/DATA/LANDMARK.CFG:2: colour: \"orange\""), std::string::npos)
      << r.out;
}

TEST(MsCli, WlanWritesValidSettingsAndRefusesBadOnes) {
  const fs::path d = freshDir("cli-wlan");
  const std::string out = (d / "WLANDFLT.TXT").string();
  Ran r = hakobu({"ms", "wlan", "--out", out, "ESSID=lab", "HOSTNAME=TOOLONGNAME"});
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("HOSTNAME 'TOOLONGNAME' must be 1 to 8"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));
  r = hakobu({"ms", "wlan", "--out", out, "ESSID=lab", "HOSTNAME=AIBO", "WEPENABLE=1", "WEPKEY=AIBO2"});
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(readFile(out).find("WEPKEY=AIBO2\r\n"), std::string::npos);
}

TEST(MsCli, ImageFlashCutAndCheckThroughTheCommand) {
  if (!haveMtools()) {
    GTEST_SKIP() << "mtools not installed";
  }
  const fs::path d = freshDir("cli-flash");
  writeGoodTree(d / "tree");
  const auto stubs = planStubs(d / "stubs");
  const std::string img = (d / "ms.img").string();
  Ran r = hakobu({"ms", "image", img});
  ASSERT_EQ(r.status, 0) << r.out;
  r = hakobu(withStubs({"ms", "flash", "--to", img, "--from", (d / "tree").string()}, stubs),
             "HAKOBU_MS_FAIL_AFTER=2");
  EXPECT_EQ(r.status, 75) << r.out;
  EXPECT_NE(r.out.find("simulated interruption after step 2"), std::string::npos) << r.out;
  r = hakobu(withStubs({"ms", "check", img}, stubs));
  EXPECT_EQ(r.status, 1) << r.out;   // a blank stick interrupted while copying: still no OPEN-R/MW
  EXPECT_NE(r.out.find("OBJECT.CFG: missing"), std::string::npos) << r.out;
  r = hakobu(withStubs({"ms", "flash", "--to", img, "--from", (d / "tree").string()}, stubs));
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("removed OPEN-R/MW.TMP left by an interrupted flash"), std::string::npos) << r.out;
  r = hakobu(withStubs({"ms", "check", img}, stubs));
  EXPECT_EQ(r.status, 0) << r.out;
  // A tree with an error is refused before anything is written.
  writeFile(d / "tree/OPEN-R/MW/DATA/lower.cfg", "x");
  r = hakobu(withStubs({"ms", "flash", "--to", img, "--from", (d / "tree").string()}, stubs));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("nothing written"), std::string::npos) << r.out;
}

// `make ms` without an SDK: everything but the .BIN and system files, and it says why.
TEST(MakeMs, WithoutTheSdkBuildsTheTreeAndSaysWhy) {
  const fs::path d = freshDir("make-ms");
  const fs::path build = fs::path(HAKOBU_CLI).parent_path().parent_path();
  const std::string script = std::string(HAKOBU_SOURCE_DIR) + "/tools/make-ms.sh";
  const std::string cmd = "env -u OPENRSDK_ROOT ESSID=labnet IP=192.168.1.50 " + script + " " + build.string() +
                          " " + (d / "ms").string() + " > " + (d / "log").string() + " 2>&1";
  const int rc = std::system(cmd.c_str());
  const std::string log = readFile(d / "log");
  EXPECT_NE(log.find("OPENRSDK_ROOT is not set"), std::string::npos) << log;
  EXPECT_NE(log.find("no .BIN files"), std::string::npos) << log;
  const auto t = readTree(d / "ms");
  EXPECT_EQ(t.at("OPEN-R/MW/CONF/CONNECT.CFG"), readFile(fs::path(HAKOBU_SOURCE_DIR) / "MS/OPEN-R/MW/CONF/CONNECT.CFG"));
  EXPECT_EQ(t.at("OPEN-R/MW/CONF/OBJECT.CFG"), readFile(fs::path(HAKOBU_SOURCE_DIR) / "MS/OPEN-R/MW/CONF/OBJECT.CFG"));
  const std::string wlan = t.at("OPEN-R/SYSTEM/CONF/WLANDFLT.TXT");
  EXPECT_NE(wlan.find("ESSID=labnet\r\n"), std::string::npos) << wlan;
  EXPECT_NE(wlan.find("USE_DHCP=0\r\nETHER_IP=192.168.1.50\r\n"), std::string::npos) << wlan;
  for (const auto& kv : t) EXPECT_EQ(kv.first.find(".BIN"), std::string::npos) << kv.first;
  // With every object's stub.cfg in the source tree, the tree it built passes the check.
  bool all_stubs = true;
  for (const char* o : {"vision", "cognition", "locomotion", "console"})
    all_stubs = all_stubs && fs::exists(fs::path(HAKOBU_SOURCE_DIR) / "firmware" / o / "stub.cfg");
  if (all_stubs) {
    EXPECT_EQ(WEXITSTATUS(rc), 0) << log;
  }
  // And with the object plan's stubs it passes now.
  const auto stubs = planStubs(d / "stubs");
  const Ran r = hakobu(withStubs({"ms", "check", (d / "ms").string()}, stubs));
  EXPECT_EQ(r.status, 0) << r.out;
}

TEST(MakeMs, BadNetworkSettingsStopIt) {
  const fs::path d = freshDir("make-ms-bad");
  const fs::path build = fs::path(HAKOBU_CLI).parent_path().parent_path();
  const std::string cmd = "env -u OPENRSDK_ROOT ESSID=labnet IP=10.0.0.300 " + std::string(HAKOBU_SOURCE_DIR) +
                          "/tools/make-ms.sh " + build.string() + " " + (d / "ms").string() + " > " +
                          (d / "log").string() + " 2>&1";
  const int rc = std::system(cmd.c_str());
  EXPECT_NE(WEXITSTATUS(rc), 0);
  EXPECT_NE(readFile(d / "log").find("ETHER_IP '10.0.0.300' is not an IPv4 address"), std::string::npos)
      << readFile(d / "log");
}

// Option errors name the option and what it needs; nothing is written.
TEST(MsCli, BadOptionsAreNamed) {
  Ran r = hakobu({"ms", "image", "--size", "big", "/tmp/hakobu_ms_cli_never.img"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("hakobu ms image: --size needs a whole number from 1 to 1048576, not 'big'"),
            std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists("/tmp/hakobu_ms_cli_never.img"));
  r = hakobu({"ms", "check", "--capacity"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("hakobu ms check: --capacity needs a value"), std::string::npos) << r.out;
  r = hakobu({"ms", "flash", "--to", "/tmp/x", "--fast"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("hakobu ms flash: unknown option '--fast'"), std::string::npos) << r.out;
  r = hakobu({"ms", "wlan", "--out", "/tmp/hakobu_ms_cli_never.txt", "ESSID"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("'ESSID' is not a setting (KEY=VALUE)"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists("/tmp/hakobu_ms_cli_never.txt"));
}

}  // namespace
}  // namespace hakobu::ms


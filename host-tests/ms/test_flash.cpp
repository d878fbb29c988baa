// hakobu ms flash and ms image: into FAT images with mtools and into
// folders (a mounted stick), read back, refusals, and a cut at every step.
#include <gtest/gtest.h>

#include <stdexcept>

#include "host-tests/ms/ms_fixture.h"
#include "tools/ms/check.h"
#include "tools/ms/flash.h"
#include "tools/ms/image.h"
#include "tools/ms/stick.h"

namespace hakobu::ms {
namespace {

using namespace testing;

bool haveMtools() { return runProgram({"mformat", "--version"}, nullptr) == 0; }

#define REQUIRE_MTOOLS()                                                   \
  do {                                                                     \
    if (!haveMtools()) {                                                   \
      GTEST_SKIP() << "mtools not installed (tools/deps.sh installs it)"; \
    }                                                                      \
  } while (0)

class FlashTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = freshDir(std::string("flash-") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    writeGoodTree(dir / "a");
    writeGoodTree(dir / "b");
    writeFile(dir / "b/OPEN-R/MW/DATA/PARAMS.CFG", "max_walk 250\nsafe 150\n");
    writeFile(dir / "b/OPEN-R/MW/DATA/CONSOLE.LOG", std::string(40000, '\x05'));   // spans clusters
    stubs = planStubs(dir / "stubs");
  }
  std::string image(const std::string& name = "ms.img", std::uint64_t mb = 32) {
    const std::string p = (dir / name).string();
    std::string err;
    EXPECT_TRUE(makeBlankImage(p, mb << 20, &err)) << err;
    return p;
  }
  // What the stick holds, read back with mtools (or copied from a folder).
  std::map<std::string, std::string> contents(const std::string& target, const std::string& tag) {
    std::string err;
    auto s = openStick(target, &err);
    EXPECT_TRUE(s) << err;
    const fs::path out = dir / ("readback-" + tag);
    fs::remove_all(out);
    fs::create_directories(out);
    EXPECT_TRUE(s->extract(out.string())) << s->error();
    return readTree(out);
  }
  Diags checkStick(const std::string& target, const std::string& tag) {
    std::string err;
    auto s = openStick(target, &err);
    const fs::path out = dir / ("check-" + tag);
    fs::remove_all(out);
    fs::create_directories(out);
    s->extract(out.string());
    CheckOptions o;
    o.stub_files = stubs;
    return checkTree(out.string(), o);
  }
  static std::map<std::string, std::string> under(const std::map<std::string, std::string>& t, const std::string& prefix) {
    std::map<std::string, std::string> r;
    for (const auto& kv : t)
      if (kv.first.rfind(prefix, 0) == 0) r[kv.first.substr(prefix.size())] = kv.second;
    return r;
  }
  FlashResult flash(const std::string& src, const std::string& target, FlashOptions o = {}) {
    std::string err;
    auto s = openStick(target, &err);
    EXPECT_TRUE(s) << err;
    return flashTree(src, *s, o);
  }
  fs::path dir;
  std::vector<std::string> stubs;
};

TEST_F(FlashTest, BlankImageIsA32MbFat12StickWith16KbClusters) {
  REQUIRE_MTOOLS();
  const std::string img = image();
  EXPECT_EQ(fs::file_size(img), 32u << 20);
  std::string info;
  ASSERT_EQ(runProgram({"minfo", "-i", img, "::"}, &info), 0);
  EXPECT_NE(info.find("cluster size: 32 sectors"), std::string::npos) << info;
  EXPECT_NE(info.find("sector size: 512 bytes"), std::string::npos);
  std::string err;
  auto s = openStick(img, &err);
  ASSERT_TRUE(s);
  EXPECT_TRUE(s->isDir("OPEN-R"));
  EXPECT_EQ(s->clusterBytes(), 16384u);
  EXPECT_EQ(s->freeBytes(), usableBytes(32u << 20, 16384) - 16384);   // OPEN-R takes a cluster
  // The FAT type: fewer than 4085 clusters is FAT12 by definition; say so in the boot sector too.
  const std::string boot = readFile(img).substr(0x36, 8);
  EXPECT_EQ(boot, "FAT12   ");
}

TEST_F(FlashTest, ImageRefusesToReplaceAFileThatIsNotAnImage) {
  REQUIRE_MTOOLS();
  writeFile(dir / "notes.txt", "mine");
  std::string err;
  EXPECT_FALSE(makeBlankImage((dir / "notes.txt").string(), 32u << 20, &err));
  EXPECT_NE(err.find("not a FAT image; not replacing it"), std::string::npos);
  EXPECT_EQ(readFile(dir / "notes.txt"), "mine");
  const std::string img = image();
  EXPECT_TRUE(makeBlankImage(img, 32u << 20, &err)) << err;   // an image may be remade
}

TEST_F(FlashTest, FlashIntoABlankImageReadsBackAsTheSameTree) {
  REQUIRE_MTOOLS();
  const std::string img = image();
  const FlashResult r = flash((dir / "b").string(), img);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.files, readTree(dir / "b").size());
  EXPECT_EQ(contents(img, "1"), readTree(dir / "b"));
  EXPECT_FALSE(hasErrors(checkStick(img, "1")));
}

TEST_F(FlashTest, SecondFlashKeepsThePreviousMwAsBackup) {
  REQUIRE_MTOOLS();
  const std::string img = image();
  ASSERT_TRUE(flash((dir / "a").string(), img).ok);
  const FlashResult r = flash((dir / "b").string(), img);
  ASSERT_TRUE(r.ok) << r.error;
  const auto t = contents(img, "2");
  EXPECT_EQ(under(t, "OPEN-R/MW/"), under(readTree(dir / "b"), "OPEN-R/MW/"));
  EXPECT_EQ(under(t, "OPEN-R/MW.OLD/"), under(readTree(dir / "a"), "OPEN-R/MW/"));
  EXPECT_EQ(t.count("OPEN-R/MW.TMP/CONF/OBJECT.CFG"), 0u);
  EXPECT_EQ(t.count("OPEN-R/MW.NEW/CONF/OBJECT.CFG"), 0u);
}

TEST_F(FlashTest, KeepsTheSticksSystemUnlessAskedToReplaceIt) {
  REQUIRE_MTOOLS();
  const std::string img = image();
  // A stick with Sony's system on it.
  writeGoodTree(dir / "sony");
  writeFile(dir / "sony/OPEN-R/SYSTEM/OBJS/VRCOMM.BIN", "sony system");
  ASSERT_TRUE(flash((dir / "sony").string(), img, FlashOptions{true, false, {}, {}}).ok);
  writeFile(dir / "b/OPEN-R/SYSTEM/CONF/WLANDFLT.TXT", "ESSID=other\r\n");
  ASSERT_TRUE(flash((dir / "b").string(), img).ok);
  auto t = contents(img, "kept");
  EXPECT_EQ(t["OPEN-R/SYSTEM/OBJS/VRCOMM.BIN"], "sony system");
  EXPECT_EQ(t["OPEN-R/SYSTEM/CONF/WLANDFLT.TXT"], "ESSID=other\r\n");   // settings do go on
  EXPECT_EQ(t["OPEN-R/SYSTEM/CONF/WLANDFLT.OLD"], goodWlan());
  FlashOptions replace;
  replace.replace_system = true;
  ASSERT_TRUE(flash((dir / "b").string(), img, replace).ok);
  t = contents(img, "replaced");
  EXPECT_EQ(t.count("OPEN-R/SYSTEM/OBJS/VRCOMM.BIN"), 0u);
  EXPECT_EQ(t["OPEN-R/SYSTEM.OLD/OBJS/VRCOMM.BIN"], "sony system");
}

TEST_F(FlashTest, RefusesATargetThatIsNotAnAiboStickUnlessForced) {
  REQUIRE_MTOOLS();
  const std::string img = (dir / "plain.img").string();
  writeFile(img, "");
  fs::resize_file(img, 32u << 20);
  ASSERT_EQ(runProgram({"mformat", "-i", img, "-c", "32", "-h", "2", "-s", "32", "-t", "1024", "::"}, nullptr), 0);
  FlashResult r = flash((dir / "a").string(), img);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("does not look like an AIBO Memory Stick"), std::string::npos) << r.error;
  EXPECT_TRUE(contents(img, "plain").empty());
  FlashOptions force;
  force.force = true;
  r = flash((dir / "a").string(), img, force);
  EXPECT_TRUE(r.ok) << r.error;
  EXPECT_EQ(contents(img, "forced"), readTree(dir / "a"));
}

TEST_F(FlashTest, RefusesWhenSpaceIsShortAndWritesNothing) {
  REQUIRE_MTOOLS();
  const std::string img = image("small.img", 1);
  writeFile(dir / "b/OPEN-R/MW/DATA/BIG.DAT", std::string(1200000, 'x'));
  const FlashResult r = flash((dir / "b").string(), img);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("not enough space"), std::string::npos) << r.error;
  EXPECT_EQ(r.steps, 0u);
  EXPECT_TRUE(contents(img, "small").empty());
}

TEST_F(FlashTest, FlashIntoAFolderLikeAMountedStick) {
  const fs::path stick = dir / "mounted";
  fs::create_directories(stick / "OPEN-R");
  ASSERT_TRUE(flash((dir / "a").string(), stick.string()).ok);
  ASSERT_TRUE(flash((dir / "b").string(), stick.string()).ok);
  const auto t = readTree(stick);
  EXPECT_EQ(under(t, "OPEN-R/MW/"), under(readTree(dir / "b"), "OPEN-R/MW/"));
  EXPECT_EQ(under(t, "OPEN-R/MW.OLD/"), under(readTree(dir / "a"), "OPEN-R/MW/"));
}

// A stick whose read-back differs from what was written (a failing card).
class CorruptingStick : public Stick {
 public:
  explicit CorruptingStick(std::unique_ptr<Stick> s) : s_(std::move(s)) {}
  std::string describe() const override { return s_->describe(); }
  bool exists(const std::string& p) override { return s_->exists(p); }
  bool isDir(const std::string& p) override { return s_->isDir(p); }
  bool mkdir(const std::string& p) override { return s_->mkdir(p); }
  bool put(const std::string& l, const std::string& p) override { return s_->put(l, p); }
  bool get(const std::string& p, const std::string& l) override {
    if (!s_->get(p, l)) return false;
    if (p.find("PARAMS") != std::string::npos) writeFile(l, readFile(l) + "!");
    return true;
  }
  bool rename(const std::string& a, const std::string& b) override { return s_->rename(a, b); }
  bool removeTree(const std::string& p) override { return s_->removeTree(p); }
  std::uint64_t freeBytes() override { return s_->freeBytes(); }
  std::uint32_t clusterBytes() override { return s_->clusterBytes(); }
  std::uint64_t capacityBytes() override { return s_->capacityBytes(); }
  std::uint64_t treeBytes(const std::string& p) override { return s_->treeBytes(p); }
  bool extract(const std::string& d) override { return s_->extract(d); }

 private:
  std::unique_ptr<Stick> s_;
};

TEST_F(FlashTest, ReadBackMismatchLeavesTheStickAsItWas) {
  const fs::path stick = dir / "bad-card";
  fs::create_directories(stick / "OPEN-R");
  ASSERT_TRUE(flash((dir / "a").string(), stick.string()).ok);
  const auto before = readTree(stick);
  std::string err;
  CorruptingStick bad(openStick(stick.string(), &err));
  const FlashResult r = flashTree((dir / "b").string(), bad, {});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("does not match"), std::string::npos) << r.error;
  EXPECT_EQ(readTree(stick), before);
}

struct Cut : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// GIVEN a stick flashed with tree a, WHEN flashing tree b is cut off after
// step N (for every N), THEN the stick passes `ms check` with OPEN-R/MW
// wholly a or wholly b, or (the one rename window) `recover` makes it so.
TEST_F(FlashTest, ACutAtAnyStepLeavesAStickThatPassesTheCheck) {
  REQUIRE_MTOOLS();
  const std::string golden = image("golden.img");
  ASSERT_TRUE(flash((dir / "a").string(), golden).ok);
  const std::string full_img = (dir / "full.img").string();
  fs::copy_file(golden, full_img);
  const FlashResult full = flash((dir / "b").string(), full_img);
  ASSERT_TRUE(full.ok) << full.error;
  ASSERT_GE(full.steps, 10u);
  const auto mw_a = under(readTree(dir / "a"), "OPEN-R/MW/");
  const auto mw_b = under(readTree(dir / "b"), "OPEN-R/MW/");
  unsigned recovered = 0;
  for (unsigned n = 1; n < full.steps; ++n) {
    SCOPED_TRACE("cut after step " + std::to_string(n));
    const std::string img = (dir / "cut.img").string();
    fs::remove(img);
    fs::copy_file(golden, img);
    FlashOptions o;
    std::string cut_at;
    o.on_step = [n, &cut_at](unsigned step, const std::string& what) {
      if (step == n) {
        cut_at = what;
        throw Cut(what);
      }
    };
    EXPECT_THROW(flash((dir / "b").string(), img, o), Cut);
    Diags d = checkStick(img, "cut");
    if (hasErrors(d)) {
      // Only the moment between "MW -> MW.OLD" and "MW.NEW -> MW" may need recovery.
      EXPECT_NE(cut_at.find(".OLD"), std::string::npos) << cut_at;
      std::string err;
      auto s = openStick(img, &err);
      std::vector<std::string> done;
      ASSERT_TRUE(recoverStick(*s, {"OPEN-R/SYSTEM/CONF/WLANDFLT.TXT"}, &done, &err)) << err;
      EXPECT_FALSE(done.empty());
      d = checkStick(img, "recovered");
      ++recovered;
    }
    std::string all;
    for (const auto& x : d) all += x.str() + "\n";
    EXPECT_FALSE(hasErrors(d)) << "after '" << cut_at << "':\n" << all;
    const auto mw = under(contents(img, "cut"), "OPEN-R/MW/");
    EXPECT_TRUE(mw == mw_a || mw == mw_b) << "OPEN-R/MW is a mixture after '" << cut_at << "'";
    // And a new flash always completes from there.
    const FlashResult again = flash((dir / "b").string(), img);
    ASSERT_TRUE(again.ok) << again.error;
    EXPECT_EQ(under(contents(img, "again"), "OPEN-R/MW/"), mw_b);
  }
  EXPECT_LE(recovered, 2u);   // the MW and the WLANDFLT.TXT rename windows
}

}  // namespace
}  // namespace hakobu::ms

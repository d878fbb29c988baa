// WLANDFLT.TXT: what is accepted and each way it can be wrong.
#include <gtest/gtest.h>

#include "host-tests/ms/ms_fixture.h"
#include "tools/ms/names.h"
#include "tools/ms/wlan.h"

namespace hakobu::ms {
namespace {

TEST(Wlan, GoodSettingsParseAndRenderBackTheSame) {
  WlanSettings s;
  Diags d;
  ASSERT_TRUE(parseWlan(testing::goodWlan(), "WLANDFLT.TXT", &s, &d)) << (d.empty() ? "" : d[0].str());
  EXPECT_EQ(*s.find("ESSID"), "labnet");
  EXPECT_EQ(*s.find("ETHER_IP"), "192.168.1.50");
  WlanSettings again;
  Diags d2;
  ASSERT_TRUE(parseWlan(renderWlan(s), "again", &again, &d2));
  EXPECT_EQ(again.values, s.values);
}

// Regression (fuzz_wlan): a file in another key order renders in the
// canonical order and still parses back to the same settings.
TEST(Wlan, RenderUsesCanonicalOrderAndKeepsEverySetting) {
  WlanSettings s, again;
  Diags d;
  ASSERT_TRUE(parseWlan("ESSID=x\nHOSTNAME=1\n# c\n", "W", &s, &d));
  const std::string out = renderWlan(s);
  EXPECT_LT(out.find("HOSTNAME=1\r\n"), out.find("ESSID=x\r\n"));
  ASSERT_TRUE(parseWlan(out, "again", &again, &d));
  ASSERT_EQ(again.values.size(), 2u);
  EXPECT_EQ(*again.find("ESSID"), "x");
  EXPECT_EQ(*again.find("HOSTNAME"), "1");
}

TEST(Wlan, CommentsBlankLinesAndSpacesAreFine) {
  Diags d;
  EXPECT_TRUE(parseWlan("# net\n\n  ESSID = lab net \nWEPENABLE=1\nWEPKEY=0xAD4278E4A4\n", "W", nullptr, &d))
      << d[0].str();
}

struct Bad {
  const char* text;
  unsigned line;        // expected line of the first error
  const char* says;     // part of its message
};
// Readable test parameters (gtest prints unknown structs as raw bytes).
static void PrintTo(const Bad& c, std::ostream* os) { *os << ::testing::PrintToString(c.text) << " (error on line " << c.line << ")"; }

class WlanBad : public ::testing::TestWithParam<Bad> {};

TEST_P(WlanBad, IsAnErrorOnItsLine) {
  Diags d;
  EXPECT_FALSE(parseWlan(GetParam().text, "WLANDFLT.TXT", nullptr, &d));
  ASSERT_FALSE(d.empty());
  EXPECT_EQ(d[0].line, GetParam().line) << d[0].str();
  EXPECT_NE(d[0].message.find(GetParam().says), std::string::npos) << d[0].str();
  EXPECT_EQ(d[0].str().rfind("WLANDFLT.TXT:", 0), 0u);
}

INSTANTIATE_TEST_SUITE_P(
    Table, WlanBad,
    ::testing::Values(
        Bad{"ESSID=a\nHOSTNAME=TOOLONGNAME\n", 2, "HOSTNAME 'TOOLONGNAME' must be 1 to 8"},
        Bad{"ESSID=a\nHOSTNAME=AI BO\n", 2, "HOSTNAME"},
        Bad{"ESSID=a\nWEPENABLE=1\nWEPKEY=1234\n", 3, "5 or 13 characters"},
        Bad{"ESSID=a\nWEPENABLE=1\nWEPKEY=0x12345\n", 3, "10 or 26 hex digits"},
        Bad{"ESSID=a\nWEPENABLE=1\n", 2, "needs a WEPKEY"},
        Bad{"ESSID=a\nWEPENABLE=yes\n", 2, "WEPENABLE must be 0 or 1"},
        Bad{"ESSID=a\nAPMODE=3\n", 2, "APMODE must be 0"},
        Bad{"ESSID=a\nCHANNEL=15\n", 2, "CHANNEL must be 1 to 14"},
        Bad{"ESSID=a\nUSE_DHCP=0\nETHER_IP=192.168.1.256\n", 3, "not an IPv4"},
        Bad{"ESSID=a\nETHER_IP=192.168.1\n", 2, "not an IPv4"},
        Bad{"ESSID=a\nETHER_IP=192.168.01.1\n", 2, "not an IPv4"},
        Bad{"ESSID=a\nETHER_NETMASK=255.0.255.0\n", 2, "not a netmask"},
        Bad{"ESSID=a\nUSE_DHCP=0\nETHER_IP=10.0.0.2\nETHER_NETMASK=255.0.0.0\n", 2, "needs IP_GATEWAY"},
        Bad{"ESID=a\n", 1, "unknown setting 'ESID'"},
        Bad{"ESSID=a\nESSID=b\n", 2, "set again (first at line 1)"},
        Bad{"ESSID=a\njust words\n", 2, "expected KEY=VALUE"},
        Bad{"HOSTNAME=AIBO\n", 0, "ESSID is missing"},
        Bad{"ESSID=\x01\x02\n", 1, "control or non-ASCII"}));

TEST(Names83, Table) {
  for (const char* ok : {"OPEN-R", "MW", "OBJECT.CFG", "WLANDFLT.TXT", "A", "A_B-C.X", "12345678.123"})
    EXPECT_TRUE(isName83(ok)) << ok;
  for (const char* bad : {"object.cfg", "Vision.bin", "TOOLONGNAME", "A.BCDE", "A.", ".CFG", "A.B.C", "A B",
                          "CAFÉ", "MS~1", ""})
    EXPECT_FALSE(isName83(bad)) << bad;
}

}  // namespace
}  // namespace hakobu::ms

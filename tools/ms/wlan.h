// OPEN-R/SYSTEM/CONF/WLANDFLT.TXT (and WLANCONF.TXT, which overrides it):
// the robot's network settings, one KEY=VALUE per line, '#' comments.
//
//   HOSTNAME=AIBO          1..8 of A-Z a-z 0-9 -
//   ESSID=labnet           1..32 printable characters, required
//   WEPENABLE=1            0 or 1
//   WEPKEY=AIBO2           with WEP on: 5 or 13 characters, or 0x + 10/26 hex digits
//   APMODE=1               0 ad hoc, 1 access point, 2 auto
//   CHANNEL=3              1..14
//   USE_DHCP=0             0 or 1; with 0, ETHER_IP, ETHER_NETMASK, IP_GATEWAY required
//   ETHER_IP=192.168.0.20  dotted IPv4 (also ETHER_NETMASK, IP_GATEWAY, DNS_SERVER_1/2)
//   DNS_DEFDNAME=lab.net   SSDP_ENABLE=0|1
//
// Unknown and repeated keys are errors (a misspelt ESSID is a robot that
// never joins the network).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "tools/ms/diag.h"

namespace hakobu::ms {

struct WlanSettings {
  std::vector<std::pair<std::string, std::string>> values;   // in file order
  std::vector<unsigned> lines;                               // line of each value
  const std::string* find(const std::string& key) const;
  void set(const std::string& key, const std::string& value);   // replaces or appends
};

// Parses and validates; every problem goes into *diags as FILE:LINE:.
// Returns true when there is no error.  Any bytes are safe.
bool parseWlan(const std::string& text, const std::string& file, WlanSettings* out, Diags* diags);
// Validates settings assembled in memory (file names the origin in messages).
bool validateWlan(const WlanSettings& s, const std::string& file, Diags* diags);
// The file's text, keys in canonical order, CR LF line ends (DOS, as Sony's).
std::string renderWlan(const WlanSettings& s);
// The keys WLANDFLT.TXT may hold.
const std::vector<std::string>& wlanKeys();
bool isIPv4(const std::string& s);

}  // namespace hakobu::ms

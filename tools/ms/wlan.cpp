#include "tools/ms/wlan.h"

#include <cctype>
#include <cstdint>

namespace hakobu::ms {

std::string Diag::str() const {
  std::string s = file;
  if (line) s += ":" + std::to_string(line);
  s += ": ";
  if (warning) s += "warning: ";
  return s + message;
}

const std::vector<std::string>& wlanKeys() {
  static const std::vector<std::string> k = {"HOSTNAME", "ESSID", "WEPENABLE", "WEPKEY", "APMODE",
                                             "CHANNEL", "USE_DHCP", "ETHER_IP", "ETHER_NETMASK",
                                             "IP_GATEWAY", "DNS_SERVER_1", "DNS_SERVER_2",
                                             "DNS_DEFDNAME", "SSDP_ENABLE"};
  return k;
}

const std::string* WlanSettings::find(const std::string& key) const {
  for (const auto& kv : values)
    if (kv.first == key) return &kv.second;
  return nullptr;
}

void WlanSettings::set(const std::string& key, const std::string& value) {
  for (auto& kv : values)
    if (kv.first == key) {
      kv.second = value;
      return;
    }
  values.emplace_back(key, value);
  lines.push_back(0);
}

namespace {

std::string trim(const std::string& s) {
  std::size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t' || s[b] == '\r')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r')) --e;
  return s.substr(b, e - b);
}

// A printable, bounded rendering of a value for messages.
std::string shown(const std::string& v) {
  std::string o;
  for (unsigned char c : v.substr(0, 40)) o += (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
  return v.size() > 40 ? o + "..." : o;
}

bool isKnown(const std::string& k) {
  for (const auto& x : wlanKeys())
    if (x == k) return true;
  return false;
}

bool isHex(char c) { return std::isxdigit(static_cast<unsigned char>(c)) != 0; }

bool netmaskOk(const std::string& s) {
  std::uint32_t v = 0;
  std::size_t i = 0;
  for (int part = 0; part < 4; ++part) {
    std::uint32_t x = 0;
    while (i < s.size() && s[i] != '.') x = x * 10 + static_cast<std::uint32_t>(s[i++] - '0');
    ++i;
    v = (v << 8) | x;
  }
  const std::uint32_t inv = ~v;
  return v != 0 && (inv & (inv + 1)) == 0;   // ones then zeros
}

}  // namespace

bool isIPv4(const std::string& s) {
  int parts = 0;
  std::size_t i = 0;
  while (parts < 4) {
    std::size_t start = i;
    unsigned v = 0;
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i])) && i - start < 3)
      v = v * 10 + static_cast<unsigned>(s[i++] - '0');
    const std::size_t n = i - start;
    if (n == 0 || v > 255 || (n > 1 && s[start] == '0')) return false;
    ++parts;
    if (parts < 4) {
      if (i >= s.size() || s[i] != '.') return false;
      ++i;
    }
  }
  return i == s.size();
}

bool validateWlan(const WlanSettings& s, const std::string& file, Diags* diags) {
  const std::size_t before = diags->size();
  auto lineOf = [&](const std::string& key) -> unsigned {
    for (std::size_t i = 0; i < s.values.size(); ++i)
      if (s.values[i].first == key) return i < s.lines.size() ? s.lines[i] : 0;
    return 0;
  };
  auto err = [&](const std::string& key, const std::string& msg) {
    diags->push_back(Diag{file, lineOf(key), false, msg});
  };
  auto flag = [&](const std::string& key) {
    const std::string* v = s.find(key);
    if (v && *v != "0" && *v != "1") err(key, key + " must be 0 or 1, not '" + shown(*v) + "'");
  };
  for (const auto& kv : s.values) {
    if (!isKnown(kv.first)) err(kv.first, "unknown setting '" + shown(kv.first) + "'");
    for (unsigned char c : kv.second)
      if (c < 0x20 || c >= 0x7f) {
        err(kv.first, kv.first + " holds a control or non-ASCII byte");
        break;
      }
  }
  if (const std::string* h = s.find("HOSTNAME")) {
    bool ok = !h->empty() && h->size() <= 8;
    for (char c : *h) ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '-');
    if (!ok) err("HOSTNAME", "HOSTNAME '" + shown(*h) + "' must be 1 to 8 letters, digits or '-'");
  }
  const std::string* essid = s.find("ESSID");
  if (!essid) diags->push_back(Diag{file, 0, false, "ESSID is missing: the robot would join no network"});
  else if (essid->empty() || essid->size() > 32) err("ESSID", "ESSID must be 1 to 32 characters");
  flag("WEPENABLE");
  flag("USE_DHCP");
  flag("SSDP_ENABLE");
  const std::string* wep = s.find("WEPENABLE");
  const std::string* key = s.find("WEPKEY");
  if (wep && *wep == "1") {
    if (!key) {
      diags->push_back(Diag{file, lineOf("WEPENABLE"), false, "WEPENABLE=1 needs a WEPKEY"});
    } else {
      bool hex = key->size() > 2 && (*key)[0] == '0' && ((*key)[1] == 'x' || (*key)[1] == 'X');
      if (hex) {
        const std::string digits = key->substr(2);
        bool ok = digits.size() == 10 || digits.size() == 26;
        for (char c : digits) ok = ok && isHex(c);
        if (!ok) err("WEPKEY", "WEPKEY 0x... must have 10 or 26 hex digits, has " + std::to_string(digits.size()));
      } else if (key->size() != 5 && key->size() != 13) {
        err("WEPKEY", "WEPKEY must be 5 or 13 characters (or 0x + 10/26 hex digits), has " +
                          std::to_string(key->size()));
      }
    }
  }
  if (const std::string* m = s.find("APMODE"))
    if (*m != "0" && *m != "1" && *m != "2")
      err("APMODE", "APMODE must be 0 (ad hoc), 1 (access point) or 2 (auto), not '" + shown(*m) + "'");
  if (const std::string* c = s.find("CHANNEL")) {
    bool ok = !c->empty() && c->size() <= 2;
    for (char ch : *c) ok = ok && std::isdigit(static_cast<unsigned char>(ch));
    if (!ok || std::stoi(*c) < 1 || std::stoi(*c) > 14) err("CHANNEL", "CHANNEL must be 1 to 14, not '" + shown(*c) + "'");
  }
  for (const char* k : {"ETHER_IP", "ETHER_NETMASK", "IP_GATEWAY", "DNS_SERVER_1", "DNS_SERVER_2"}) {
    const std::string* v = s.find(k);
    if (v && !isIPv4(*v)) err(k, std::string(k) + " '" + shown(*v) + "' is not an IPv4 address like 192.168.0.20");
  }
  if (const std::string* m = s.find("ETHER_NETMASK"))
    if (isIPv4(*m) && !netmaskOk(*m)) err("ETHER_NETMASK", "ETHER_NETMASK '" + *m + "' is not a netmask (ones, then zeros)");
  const std::string* dhcp = s.find("USE_DHCP");
  if (dhcp && *dhcp == "0")
    for (const char* k : {"ETHER_IP", "ETHER_NETMASK", "IP_GATEWAY"})
      if (!s.find(k))
        diags->push_back(Diag{file, lineOf("USE_DHCP"), false,
                              std::string("USE_DHCP=0 needs ") + k +
                                  (std::string(k) == "IP_GATEWAY" ? " (ETHER_IP itself if there is no gateway)" : "")});
  return diags->size() == before;
}

bool parseWlan(const std::string& text, const std::string& file, WlanSettings* out, Diags* diags) {
  const std::size_t before = diags->size();
  WlanSettings s;
  unsigned number = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) nl = text.size();
    const std::string raw = text.substr(pos, nl - pos);
    pos = nl + 1;
    ++number;
    const std::string line = trim(raw);
    if (line.empty() || line[0] == '#') continue;
    const std::size_t eq = line.find('=');
    if (eq == std::string::npos) {
      diags->push_back(Diag{file, number, false, "expected KEY=VALUE, got '" + shown(line) + "'"});
      continue;
    }
    const std::string key = trim(line.substr(0, eq));
    const std::string value = trim(line.substr(eq + 1));
    bool repeated = false;
    for (std::size_t i = 0; i < s.values.size(); ++i)
      if (s.values[i].first == key) {
        diags->push_back(Diag{file, number, false,
                              key + " set again (first at line " + std::to_string(s.lines[i]) + ")"});
        repeated = true;
      }
    if (repeated) continue;
    s.values.emplace_back(key, value);
    s.lines.push_back(number);
  }
  validateWlan(s, file, diags);
  if (out) *out = s;
  return diags->size() == before;
}

std::string renderWlan(const WlanSettings& s) {
  std::string o = "# hakobu: network settings of the ERS-7 (written by hakobu ms wlan)\r\n";
  for (const auto& k : wlanKeys())
    if (const std::string* v = s.find(k)) o += k + "=" + *v + "\r\n";
  for (const auto& kv : s.values)
    if (!isKnown(kv.first)) o += kv.first + "=" + kv.second + "\r\n";
  return o;
}

}  // namespace hakobu::ms

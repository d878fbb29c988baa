#include "tools/ms/check.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "hal/config/connect_cfg.h"
#include "hal/config/object_cfg.h"
#include "hal/config/stub_cfg.h"
#include "firmware/setup/stick_setup.h"
#include "tools/ms/names.h"
#include "tools/ms/wlan.h"

namespace fs = std::filesystem;

namespace hakobu::ms {

namespace {

const char* const kObjectCfg = "OPEN-R/MW/CONF/OBJECT.CFG";
const char* const kConnectCfg = "OPEN-R/MW/CONF/CONNECT.CFG";
const char* const kObjs = "OPEN-R/MW/OBJS";
const char* const kData = "OPEN-R/MW/DATA";

bool readFile(const fs::path& p, std::string* out) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return false;
  std::ostringstream s;
  s << in.rdbuf();
  *out = s.str();
  return true;
}

void addConfigErrors(const config::Errors& e, Diags* d) {
  for (std::size_t i = 0; i < e.count(); ++i)
    d->push_back(Diag{e[i].file, e[i].line, false, e[i].message});
  if (e.total() > e.count())
    d->push_back(Diag{e.count() ? e[0].file : "?", 0, false,
                      std::to_string(e.total() - e.count()) + " more errors not shown"});
}

std::uint64_t roundUp(std::uint64_t n, std::uint32_t c) { return (n + c - 1) / c * c; }

}  // namespace

std::vector<std::string> defaultStubFiles(const std::string& source_dir) {
  std::vector<std::string> out;
  std::error_code ec;
  const fs::path fw = fs::path(source_dir) / "firmware";
  for (const auto& e : fs::directory_iterator(fw, ec)) {
    const fs::path stub = e.path() / "stub.cfg";
    if (fs::is_regular_file(stub, ec)) out.push_back(stub.string());
  }
  const fs::path robot = fs::path(source_dir) / "hal/openr/OVirtualRobotComm.stub.cfg";
  if (fs::is_regular_file(robot, ec)) out.push_back(robot.string());
  std::sort(out.begin(), out.end());
  return out;
}

std::uint64_t usableBytes(std::uint64_t capacity, std::uint32_t cluster) {
  const std::uint64_t sectors = capacity / 512;
  const std::uint64_t per_cluster = cluster / 512;
  if (sectors < 64 || per_cluster == 0) return 0;
  // FAT12: 1.5 bytes per cluster entry, two copies; 512 root entries of 32 bytes.
  const std::uint64_t clusters_guess = sectors / per_cluster;
  const std::uint64_t fat_sectors = (clusters_guess * 3 / 2 + 3 + 511) / 512;
  const std::uint64_t data = sectors - 1 - 2 * fat_sectors - 32;
  return data / per_cluster * cluster;
}

Diags checkTree(const std::string& root_s, const CheckOptions& opt) {
  Diags d;
  const fs::path root(root_s);
  std::error_code ec;
  if (!fs::is_directory(root, ec)) {
    d.push_back(Diag{root_s, 0, false, "not a folder"});
    return d;
  }
  if (!fs::is_directory(root / "OPEN-R", ec)) {
    d.push_back(Diag{"OPEN-R", 0, false, "missing: an AIBO stick holds an OPEN-R folder at its root"});
    return d;
  }

  // Names and size.
  std::uint64_t used = 0;
  for (auto it = fs::recursive_directory_iterator(root, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    const std::string rel = fs::relative(it->path(), root, ec).generic_string();
    const std::string name = it->path().filename().string();
    const std::string why = name83Problem(name);
    if (!why.empty()) d.push_back(Diag{rel, 0, false, "'" + name + "' is not an 8.3 name: " + why});
    if (it->is_directory(ec)) used += opt.cluster_bytes;
    else if (it->is_regular_file(ec)) used += roundUp(it->file_size(ec), opt.cluster_bytes);
    else d.push_back(Diag{rel, 0, false, "neither a file nor a folder (links cannot go on a FAT stick)"});
  }
  const std::uint64_t usable = usableBytes(opt.capacity_bytes, opt.cluster_bytes);
  if (used > usable)
    d.push_back(Diag{".", 0, false, "the tree needs " + std::to_string(used / 1024) + " KB in " +
                                        std::to_string(opt.cluster_bytes / 1024) + " KB clusters; a " +
                                        std::to_string(opt.capacity_bytes >> 20) + " MB stick holds " +
                                        std::to_string(usable / 1024) + " KB"});

  // A flash that was cut off (see flash.h for the protocol).
  for (const char* unit : {"MW", "SYSTEM"}) {
    const fs::path dir = root / "OPEN-R" / unit;
    const std::string u = std::string("OPEN-R/") + unit;
    if (!fs::exists(dir, ec) && fs::is_directory(root / (u + ".NEW"), ec))
      d.push_back(Diag{u, 0, false, "missing while " + u + ".NEW holds a verified new tree: a flash was "
                                    "interrupted; 'hakobu ms flash --recover --to STICK' finishes it"});
    if (fs::exists(root / (u + ".TMP"), ec))
      d.push_back(Diag{u + ".TMP", 0, true, "left by an interrupted flash; the robot ignores it and the "
                                            "next flash removes it"});
  }

  // OBJECT.CFG and the binaries it names.
  std::string text;
  if (!readFile(root / kObjectCfg, &text)) {
    d.push_back(Diag{kObjectCfg, 0, false, "missing: the robot would load no objects"});
  } else {
    auto cfg = std::make_unique<config::ObjectCfg>();
    config::Errors errors;
    config::parseObjectCfg(text.data(), text.size(), kObjectCfg, cfg.get(), &errors);
    addConfigErrors(errors, &d);
    std::size_t bins = 0;
    for (const auto& e : fs::directory_iterator(root / kObjs, ec))
      if (e.path().extension() == ".BIN") ++bins;
    if (cfg->count == 0 && errors.empty()) d.push_back(Diag{kObjectCfg, 0, false, "lists no objects"});
    for (std::size_t i = 0; i < cfg->count; ++i) {
      const std::string path = cfg->objects[i].path;   // "/MS/OPEN-R/..."
      const fs::path local = root / path.substr(4);
      if (fs::is_regular_file(local, ec)) continue;
      if (bins == 0)
        d.push_back(Diag{kObjectCfg, cfg->objects[i].line, true,
                         path + " is not in the tree (built without the OPEN-R SDK: no .BIN files)"});
      else
        d.push_back(Diag{kObjectCfg, cfg->objects[i].line, false, path + " does not exist"});
    }
  }

  // CONNECT.CFG against the objects' stub.cfgs.
  std::vector<std::unique_ptr<config::StubCfg>> stubs;
  for (const std::string& f : opt.stub_files) {
    auto s = std::make_unique<config::StubCfg>();
    config::Errors errors;
    if (!config::loadStubCfg(f.c_str(), s.get(), &errors)) {
      addConfigErrors(errors, &d);
      continue;
    }
    bool dup = false;
    for (const auto& other : stubs)
      if (std::string(other->object_name) == s->object_name) {
        d.push_back(Diag{f, 0, false, std::string("object ") + s->object_name + " is also declared by " + other->file});
        dup = true;
      }
    if (!dup) stubs.push_back(std::move(s));
  }
  if (!readFile(root / kConnectCfg, &text)) {
    d.push_back(Diag{kConnectCfg, 0, false, "missing: the objects would not be connected"});
  } else {
    auto cfg = std::make_unique<config::ConnectCfg>();
    config::Errors errors;
    config::parseConnectCfg(text.data(), text.size(), kConnectCfg, cfg.get(), &errors);
    addConfigErrors(errors, &d);
    for (std::size_t i = 0; i < cfg->count; ++i) {
      const config::Connection& c = cfg->connections[i];
      for (const config::PortRef* p : {&c.subject, &c.observer}) {
        const config::StubCfg* stub = nullptr;
        for (const auto& s : stubs)
          if (std::string(s->object_name) == p->object) stub = s.get();
        const char* role = p->direction == config::PortRef::kSubject ? "subject" : "observer";
        if (!stub) {
          d.push_back(Diag{kConnectCfg, c.line, false,
                           std::string("no stub.cfg declares object '") + p->object + "' (" +
                               std::to_string(opt.stub_files.size()) + " stub.cfg files read)"});
          continue;
        }
        const config::Service* svc = stub->find(p->port, p->direction);
        if (!svc) {
          d.push_back(Diag{kConnectCfg, c.line, false,
                           std::string(p->object) + " has no " + role + " '" + p->port + "' in " + stub->file});
        } else if (std::string(svc->port.data) != p->data) {
          d.push_back(Diag{kConnectCfg, c.line, false,
                           std::string(p->object) + "." + p->port + " carries " + svc->port.data + " (" +
                               stub->file + ":" + std::to_string(svc->line) + "), not " + p->data});
        }
      }
    }
  }

  // hakobu's configuration, read by the code the objects run at start-up
  // (firmware/setup), so a bad file is found here and not on the robot.
  {
    const fs::path data = root / kData;
    const std::string prefix = data.string() + "/";
    const bool tm = fs::exists(data / setup::kColourTableFile, ec), col = fs::exists(data / setup::kColourClassesFile, ec);
    setup::SetupLog log;
    auto locomotion_object = std::make_unique<locomotion::LocomotionObject>();
    setup::setUpLocomotion(*locomotion_object, data.string().c_str(), &log);
    if (!tm && !col) {
      d.push_back(Diag{kData, 0, true,
                       "no COLOR.TM / COLOR.COL: the robot's Vision object would segment nothing "
                       "(make ms COLTABLE=FILE.tm COLNAMES=FILE.col)"});
    } else {
      auto vision_object = std::make_unique<vision::VisionObject>();
      auto cognition_object = std::make_unique<cognition::CognitionObject>();
      auto parts = std::make_unique<setup::CognitionParts>();
      setup::setUpVision(*vision_object, data.string().c_str(), &log);
      parts->setUp(*cognition_object, data.string().c_str(), &log);
    }
    for (std::size_t i = 0; i < log.size(); ++i) {
      if (!log.isError(i)) continue;
      std::string m = log.line(i);
      for (std::size_t at; (at = m.find(prefix)) != std::string::npos;) m.replace(at, prefix.size(), std::string(kData) + "/");
      d.push_back(Diag{kData, 0, false, m});
    }
  }

  // Network settings and the system files.
  bool have_wlan = false;
  for (const char* f : {"OPEN-R/SYSTEM/CONF/WLANDFLT.TXT", "OPEN-R/SYSTEM/CONF/WLANCONF.TXT"}) {
    if (!readFile(root / f, &text)) continue;
    have_wlan = true;
    parseWlan(text, f, nullptr, &d);
  }
  if (!have_wlan)
    d.push_back(Diag{"OPEN-R/SYSTEM/CONF/WLANDFLT.TXT", 0, true,
                     "missing: no network settings (make ms ESSID=... or WLAN=FILE); the console needs WLAN"});
  bool system_objs = false;
  for (const auto& e : fs::directory_iterator(root / "OPEN-R/SYSTEM/OBJS", ec)) {
    (void)e;
    system_objs = true;
  }
  if (!system_objs)
    d.push_back(Diag{"OPEN-R/SYSTEM/OBJS", 0, true,
                     "no OPEN-R system files (built without the OPEN-R SDK); flash keeps the stick's own"});
  return d;
}

}  // namespace hakobu::ms

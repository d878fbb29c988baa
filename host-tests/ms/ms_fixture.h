// Memory Stick trees for the ms tests: a good tree, the object plan's
// stub.cfgs, and helpers to read a tree back.
#pragma once

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "tools/ms/check.h"

namespace hakobu::ms::testing {

namespace fs = std::filesystem;

inline void writeFile(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f << text;
}

inline std::string readFile(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// Every file under dir, relative path -> contents.
inline std::map<std::string, std::string> readTree(const fs::path& dir) {
  std::map<std::string, std::string> t;
  if (!fs::exists(dir)) return t;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) t[fs::relative(e.path(), dir).generic_string()] = readFile(e.path());
  return t;
}

// A fresh folder under the test temp dir.
inline fs::path freshDir(const std::string& name) {
  const fs::path p = fs::path(::testing::TempDir()) / ("hakobu-ms-test-" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

// The object plan (HELPERS.md) as stub.cfgs, so the checks do not depend on
// which objects of the source tree exist yet.
inline std::vector<std::string> planStubs(const fs::path& dir) {
  const std::map<std::string, std::string> stubs = {
      {"vision.cfg", "ObjectName : Vision\nNumOfOSubject : 1\nNumOfOObserver : 2\n"
                     "Service : \"Vision.Lines.LineSet.S\", null, Ready()\n"
                     "Service : \"Vision.Image.OFbkImageVectorData.O\", null, NotifyImage()\n"
                     "Service : \"Vision.Sensor.OSensorFrameVectorData.O\", null, NotifySensor()\n"},
      {"cognition.cfg", "ObjectName : Cognition\nNumOfOSubject : 4\nNumOfOObserver : 4\n"
                        "Service : \"Cognition.Waypoints.WaypointQueue.S\", null, Ready()\n"
                        "Service : \"Cognition.Head.HeadCommand.S\", null, Ready()\n"
                        "Service : \"Cognition.Target.TargetModel.S\", null, Ready()\n"
                        "Service : \"Cognition.Event.PilotEvent.S\", null, Ready()\n"
                        "Service : \"Cognition.Lines.LineSet.O\", null, NotifyLines()\n"
                        "Service : \"Cognition.Odometry.Odometry.O\", null, NotifyOdometry()\n"
                        "Service : \"Cognition.Status.WaypointStatus.O\", null, NotifyStatus()\n"
                        "Service : \"Cognition.Request.PilotRequest.O\", null, NotifyRequest()\n"},
      {"locomotion.cfg", "ObjectName : Locomotion\nNumOfOSubject : 3\nNumOfOObserver : 3\n"
                         "Service : \"Locomotion.Effector.OCommandVectorData.S\", null, Ready()\n"
                         "Service : \"Locomotion.Odometry.Odometry.S\", null, Ready()\n"
                         "Service : \"Locomotion.Status.WaypointStatus.S\", null, Ready()\n"
                         "Service : \"Locomotion.Sensor.OSensorFrameVectorData.O\", null, NotifySensor()\n"
                         "Service : \"Locomotion.Waypoints.WaypointQueue.O\", null, NotifyWaypoints()\n"
                         "Service : \"Locomotion.Head.HeadCommand.O\", null, NotifyHead()\n"},
  };
  std::vector<std::string> files;
  for (const auto& kv : stubs) {
    writeFile(dir / kv.first, kv.second);
    files.push_back((dir / kv.first).string());
  }
  // The Console's and OVirtualRobotComm's are this issue's own files.
  files.push_back(std::string(HAKOBU_SOURCE_DIR) + "/firmware/console/stub.cfg");
  files.push_back(std::string(HAKOBU_SOURCE_DIR) + "/hal/openr/OVirtualRobotComm.stub.cfg");
  return files;
}

inline const char* goodWlan() {
  return "HOSTNAME=AIBO7\r\nESSID=labnet\r\nWEPENABLE=0\r\nAPMODE=1\r\nCHANNEL=6\r\nUSE_DHCP=0\r\n"
         "ETHER_IP=192.168.1.50\r\nETHER_NETMASK=255.255.255.0\r\nIP_GATEWAY=192.168.1.1\r\n";
}

// A tree as `make ms` builds it without the SDK, from the repository's MS/.
inline void writeGoodTree(const fs::path& root) {
  const fs::path conf = fs::path(HAKOBU_SOURCE_DIR) / "MS/OPEN-R/MW/CONF";
  writeFile(root / "OPEN-R/MW/CONF/OBJECT.CFG", readFile(conf / "OBJECT.CFG"));
  writeFile(root / "OPEN-R/MW/CONF/CONNECT.CFG", readFile(conf / "CONNECT.CFG"));
  writeFile(root / "OPEN-R/MW/DATA/PARAMS.CFG", "max_walk 300\n");
  writeFile(root / "OPEN-R/SYSTEM/CONF/WLANDFLT.TXT", goodWlan());
}

}  // namespace hakobu::ms::testing

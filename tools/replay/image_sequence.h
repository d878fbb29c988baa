// Image sequences recorded by other AIBO tools, and hakobu logs as such
// sequences.  A directory holds YUV-PNG frames (EasyTrain convention: Y, U,
// V in the R, G, B slots) and an index.txt with one line per frame:
//
//   FILE<TAB>TIME_MS<TAB>TILT<TAB>PAN<TAB>NOD[<TAB>12 leg angles]
//
// head angles in radians; the optional 12 leg angles (radians) in the order
// left front, right front, left rear, right rear, each rotator, elevator,
// knee.  Without them the body stands still in the default stance.  Blank
// lines and lines starting with '#' are ignored.  An optional odometry.txt
// (written by export) holds "TIME_MS X_MM Y_MM THETA_RAD [STAMP_MS]" per
// line: when the pose was sent, the pose, and its own time stamp.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace hakobu::replay {

// Converts DIR into log bytes (camera frames, one sensor frame per image
// holding its angles, odometry when given).  False with *err naming the
// file and line.
bool importImageDir(const std::string& dir, std::vector<std::uint8_t>* log_bytes, std::string* err);
// Writes the camera frames of a log as DIR/frame_NNNNN.png + index.txt
// (joint angles at each exposure, interpolated from the sensor frames the way
// the Vision object does) + odometry.txt.  Returns frames written, -1 on error.
int exportImageDir(const std::vector<std::uint8_t>& log_bytes, const std::string& log_name, const std::string& dir,
                   std::string* err);

bool readFile(const std::string& path, std::vector<std::uint8_t>* out, std::string* err);
bool isDirectory(const std::string& path);

}  // namespace hakobu::replay

// A CMVision/Tekkotsu colour threshold map (.tm) and class names (.col),
// read by the simulator's colour checks and scenario validation (host only;
// the robot-side segmenter has its own reader in vision/).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace hakobu::sim {

class ColourTable {
 public:
  // Throws std::runtime_error naming the file and what is wrong.
  static ColourTable load(const std::string& tm_path, const std::string& col_path);
  int classify(int y, int u, int v) const;   // u = Cb, v = Cr
  int classIndex(const std::string& name) const;   // -1 if unknown
  const std::string& className(int i) const { return names_.at(static_cast<std::size_t>(i)); }

 private:
  std::vector<std::uint8_t> map_;
  bool swapped_ = false;   // header YUV8: U and V swapped in the index
  std::vector<std::string> names_;
};

}  // namespace hakobu::sim

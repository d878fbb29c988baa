#include "tools/sim/colour_table.h"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace hakobu::sim {

ColourTable ColourTable::load(const std::string& tm_path, const std::string& col_path) {
  ColourTable t;
  std::ifstream in(tm_path, std::ios::binary);
  if (!in) throw std::runtime_error(tm_path + ": cannot open");
  std::string magic, kind, dims;
  std::getline(in, magic);
  std::getline(in, kind);
  std::getline(in, dims);
  if (magic != "TMAP") throw std::runtime_error(tm_path + ":1: expected TMAP");
  if (kind == "YUV8") t.swapped_ = true;
  else if (kind != "YUV'8") throw std::runtime_error(tm_path + ":2: expected YUV'8 or YUV8, got " + kind);
  if (dims != "16 64 64") throw std::runtime_error(tm_path + ":3: only 16 64 64 tables are supported, got " + dims);
  t.map_.resize(65536);
  in.read(reinterpret_cast<char*>(t.map_.data()), 65536);
  if (in.gcount() != 65536) throw std::runtime_error(tm_path + ": short table");
  std::ifstream col(col_path);
  if (!col) throw std::runtime_error(col_path + ": cannot open");
  std::string line;
  int lineno = 0;
  while (std::getline(col, line)) {
    ++lineno;
    if (line.empty()) continue;
    std::istringstream ls(line);
    int idx;
    if (!(ls >> idx) || idx < 0 || idx > 255) throw std::runtime_error(col_path + ":" + std::to_string(lineno) + ": bad class index");
    auto q1 = line.find('"'), q2 = line.find('"', q1 + 1);
    if (q1 == std::string::npos || q2 == std::string::npos)
      throw std::runtime_error(col_path + ":" + std::to_string(lineno) + ": missing quoted class name");
    if (t.names_.size() <= static_cast<std::size_t>(idx)) t.names_.resize(static_cast<std::size_t>(idx) + 1);
    t.names_[static_cast<std::size_t>(idx)] = line.substr(q1 + 1, q2 - q1 - 1);
  }
  return t;
}

int ColourTable::classify(int y, int u, int v) const {
  if (swapped_) std::swap(u, v);
  return map_[static_cast<std::size_t>(((y >> 4) << 12) | ((u >> 2) << 6) | (v >> 2))];
}

int ColourTable::classIndex(const std::string& name) const {
  for (std::size_t i = 0; i < names_.size(); ++i)
    if (names_[i] == name) return static_cast<int>(i);
  return -1;
}

}  // namespace hakobu::sim

#include "tools/ms/flash.h"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <map>

namespace fs = std::filesystem;

namespace hakobu::ms {

namespace {

const std::array<std::uint32_t, 256>& crcTable() {
  static const std::array<std::uint32_t, 256> t = [] {
    std::array<std::uint32_t, 256> a{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      a[i] = c;
    }
    return a;
  }();
  return t;
}

std::uint32_t crcUpdate(std::uint32_t crc, const char* p, std::size_t n) {
  const auto& t = crcTable();
  for (std::size_t i = 0; i < n; ++i) crc = t[(crc ^ static_cast<unsigned char>(p[i])) & 0xFF] ^ (crc >> 8);
  return crc;
}

// "A/B/NAME.EXT" + ".TMP" -> "A/B/NAME.TMP"; folders "A/MW" -> "A/MW.TMP".
std::string sibling(const std::string& unit, bool is_dir, const char* ext) {
  if (is_dir) return unit + ext;
  const std::size_t slash = unit.rfind('/');
  const std::size_t dot = unit.rfind('.');
  const std::string base = (dot != std::string::npos && (slash == std::string::npos || dot > slash))
                               ? unit.substr(0, dot)
                               : unit;
  return base + ext;
}

std::string parentOf(const std::string& p) {
  const std::size_t slash = p.rfind('/');
  return slash == std::string::npos ? "" : p.substr(0, slash);
}

struct Unit {
  std::string path;                 // on the stick and in the tree
  bool is_dir = false;
  std::vector<std::string> dirs;    // inside a folder unit, relative, parents first
  std::vector<std::string> files;   // relative to the unit (a file unit: "")
};

class Run {
 public:
  Run(Stick& s, const FlashOptions& o, FlashResult& r) : stick_(s), opt_(o), res_(r) {}
  void step(const std::string& what) {
    ++res_.steps;
    if (opt_.on_step) opt_.on_step(res_.steps, what);
  }
  void log(const std::string& l) {
    if (opt_.log) opt_.log(l);
  }
  bool fail(const std::string& e) {
    res_.error = e;
    return false;
  }
  bool failStick() { return fail(stick_.error()); }
  Stick& stick_;
  const FlashOptions& opt_;
  FlashResult& res_;
};

bool ensureDirs(Stick& stick, const std::string& path) {
  if (path.empty() || stick.isDir(path)) return true;
  if (!ensureDirs(stick, parentOf(path))) return false;
  return stick.mkdir(path);
}

}  // namespace

std::uint32_t crc32(const std::string& bytes) {
  return crcUpdate(0xFFFFFFFFu, bytes.data(), bytes.size()) ^ 0xFFFFFFFFu;
}

bool fileCrc32(const std::string& path, std::uint32_t* crc, std::uint64_t* size) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::uint32_t c = 0xFFFFFFFFu;
  std::uint64_t n = 0;
  char buf[65536];
  while (in) {
    in.read(buf, sizeof buf);
    const std::size_t got = static_cast<std::size_t>(in.gcount());
    c = crcUpdate(c, buf, got);
    n += got;
  }
  *crc = c ^ 0xFFFFFFFFu;
  if (size) *size = n;
  return true;
}

bool recoverStick(Stick& stick, const std::vector<std::string>& file_units, std::vector<std::string>* done,
                  std::string* error) {
  auto fix = [&](const std::string& unit, bool is_dir) {
    const std::string tmp = sibling(unit, is_dir, ".TMP"), nw = sibling(unit, is_dir, ".NEW");
    if (!stick.exists(unit) && stick.exists(nw)) {
      if (!stick.rename(nw, unit)) return false;
      done->push_back("finished an interrupted flash: " + nw + " -> " + unit);
    } else if (stick.exists(nw)) {
      // U and U.NEW both exist: the cut came before U was moved aside; the
      // new copy is complete, so redo the commit from there.
      const std::string old = sibling(unit, is_dir, ".OLD");
      if (!stick.removeTree(old) || !stick.rename(unit, old) || !stick.rename(nw, unit)) return false;
      done->push_back("finished an interrupted flash: " + unit + " -> " + old + ", " + nw + " -> " + unit);
    }
    if (stick.exists(tmp)) {
      if (!stick.removeTree(tmp)) return false;
      done->push_back("removed " + tmp + " left by an interrupted flash");
    }
    return true;
  };
  for (const char* d : {"OPEN-R/MW", "OPEN-R/SYSTEM"})
    if (!fix(d, true)) return (*error = stick.error(), false);
  for (const std::string& f : file_units)
    if (!fix(f, false)) return (*error = stick.error(), false);
  return true;
}

FlashResult flashTree(const std::string& source_dir, Stick& stick, const FlashOptions& opt) {
  FlashResult res;
  Run run(stick, opt, res);
  const fs::path src(source_dir);
  std::error_code ec;
  if (!fs::is_directory(src / "OPEN-R/MW", ec)) {
    run.fail(source_dir + ": no OPEN-R/MW folder: not a Memory Stick tree (make ms builds one)");
    return res;
  }
  if (!stick.isDir("OPEN-R") && !opt.force) {
    run.fail(stick.describe() + " does not look like an AIBO Memory Stick (no OPEN-R folder at its root); "
             "--force writes it anyway");
    return res;
  }
  const bool whole_system = opt.replace_system || !stick.isDir("OPEN-R/SYSTEM");

  // Units from the tree.
  std::vector<Unit> units;
  std::vector<std::string> file_units;
  auto addDirUnit = [&](const std::string& path) {
    Unit u;
    u.path = path;
    u.is_dir = true;
    for (auto it = fs::recursive_directory_iterator(src / path, ec); !ec && it != fs::recursive_directory_iterator();
         it.increment(ec)) {
      const std::string rel = fs::relative(it->path(), src / path, ec).generic_string();
      if (it->is_directory(ec)) u.dirs.push_back(rel);
      else u.files.push_back(rel);
    }
    std::sort(u.dirs.begin(), u.dirs.end());
    std::sort(u.files.begin(), u.files.end());
    units.push_back(u);
  };
  for (auto it = fs::recursive_directory_iterator(src, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    const std::string rel = fs::relative(it->path(), src, ec).generic_string();
    if (rel == "OPEN-R/MW" || (rel == "OPEN-R/SYSTEM" && whole_system)) {
      addDirUnit(rel);
      it.disable_recursion_pending();
      continue;
    }
    if (rel == "OPEN-R/SYSTEM" || rel.rfind("OPEN-R/SYSTEM/", 0) == 0) {
      // Keeping the stick's system: only the network settings go on.
      if (rel != "OPEN-R/SYSTEM/CONF/WLANDFLT.TXT" && rel != "OPEN-R/SYSTEM/CONF/WLANCONF.TXT") continue;
    }
    if (it->is_regular_file(ec)) file_units.push_back(rel);
  }
  std::sort(file_units.begin(), file_units.end());
  std::map<std::string, std::string> temps;
  for (const std::string& f : file_units) {
    const std::string t = sibling(f, false, ".TMP");
    if (temps.count(t)) {
      run.fail("cannot flash both " + temps[t] + " and " + f + ": they share the temporary name " + t);
      return res;
    }
    temps[t] = f;
    Unit u;
    u.path = f;
    u.files.push_back("");
    units.push_back(u);
  }
  // Folders first so a cut between units leaves the programs and their
  // settings consistent as often as possible; MW last of all.
  std::stable_sort(units.begin(), units.end(), [](const Unit& a, const Unit& b) {
    auto rank = [](const Unit& u) { return u.path == "OPEN-R/MW" ? 2 : u.is_dir ? 0 : 1; };
    return rank(a) < rank(b);
  });

  std::vector<std::string> fixed;
  if (!recoverStick(stick, file_units, &fixed, &res.error)) return res;
  for (const auto& f : fixed) run.log(f);

  // Space: the new copies must fit beside the current ones; old backups may go.
  const std::uint32_t cluster = std::max<std::uint32_t>(stick.clusterBytes(), 512);
  std::uint64_t need = 0, old_backups = 0;
  for (const Unit& u : units) {
    const fs::path base = src / u.path;
    if (u.is_dir) need += cluster * (1 + u.dirs.size());
    for (const std::string& f : u.files) {
      const std::uint64_t n = fs::file_size(f.empty() ? base : base / f, ec);
      need += (n + cluster - 1) / cluster * cluster;
    }
    old_backups += stick.treeBytes(sibling(u.path, u.is_dir, ".OLD"));
  }
  const std::uint64_t free_bytes = stick.freeBytes();
  if (need > free_bytes + old_backups) {
    run.fail("not enough space on " + stick.describe() + ": the new tree needs " + std::to_string(need / 1024) +
             " KB, " + std::to_string(free_bytes / 1024) + " KB are free (" + std::to_string(old_backups / 1024) +
             " KB more after removing the old backups); nothing was written");
    return res;
  }
  const bool drop_backups_first = need > free_bytes;

  // 1. Copy to temporary names and verify.  On any failure the temporary
  // copies are removed again: the stick is as it was.
  std::vector<std::string> temps_made;
  auto abandon = [&]() {
    const std::string why = res.error.empty() ? stick.error() : res.error;
    for (const std::string& t : temps_made) stick.removeTree(t);
    res.error = why;
    return res;
  };
  for (const Unit& u : units) {
    const std::string tmp = sibling(u.path, u.is_dir, ".TMP");
    if (drop_backups_first) {
      const std::string old = sibling(u.path, u.is_dir, ".OLD");
      if (stick.exists(old)) {
        if (!stick.removeTree(old)) return abandon();
        run.step("remove " + old);
        run.log("removed the old backup " + old + " to make room");
      }
    }
    if (!ensureDirs(stick, parentOf(u.path))) return abandon();
    temps_made.push_back(tmp);
    if (u.is_dir) {
      if (!stick.mkdir(tmp)) return abandon();
      for (const std::string& d : u.dirs)
        if (!stick.mkdir(tmp + "/" + d)) return abandon();
    }
    for (const std::string& f : u.files) {
      const std::string to = f.empty() ? tmp : tmp + "/" + f;
      const std::string from = (f.empty() ? src / u.path : src / u.path / f).string();
      if (!stick.put(from, to)) return abandon();
      run.step("write " + to);
    }
    // Read back every file and compare with the tree.
    const fs::path scratch = fs::temp_directory_path() / ("hakobu-ms-" + std::to_string(::getpid()));
    for (const std::string& f : u.files) {
      const std::string on_stick = f.empty() ? tmp : tmp + "/" + f;
      const std::string from = (f.empty() ? src / u.path : src / u.path / f).string();
      std::uint32_t want = 0, got = 0;
      std::uint64_t size = 0, got_size = 0;
      if (!fileCrc32(from, &want, &size)) return run.fail("cannot read " + from), abandon();
      if (!stick.get(on_stick, scratch.string())) return abandon();
      const bool ok = fileCrc32(scratch.string(), &got, &got_size);
      fs::remove(scratch, ec);
      if (!ok || got != want || got_size != size) {
        return run.fail("read-back of " + on_stick + " on " + stick.describe() + " does not match " + from +
                        " (CRC-32 " + std::to_string(got) + " vs " + std::to_string(want) +
                        "); the stick keeps its previous contents"),
               abandon();
      }
      ++res.files;
      res.bytes += size;
    }
  }
  // 2. Commit, unit by unit.
  for (const Unit& u : units) {
    const std::string tmp = sibling(u.path, u.is_dir, ".TMP"), nw = sibling(u.path, u.is_dir, ".NEW"),
                      old = sibling(u.path, u.is_dir, ".OLD");
    if (!stick.removeTree(nw) || !stick.rename(tmp, nw)) return run.failStick(), res;
    run.step("rename " + tmp + " " + nw);
    if (stick.exists(old)) {
      if (!stick.removeTree(old)) return run.failStick(), res;
      run.step("remove " + old);
    }
    if (stick.exists(u.path)) {
      if (!stick.rename(u.path, old)) return run.failStick(), res;
      run.step("rename " + u.path + " " + old);
    }
    if (!stick.rename(nw, u.path)) return run.failStick(), res;
    run.step("rename " + nw + " " + u.path);
    run.log("installed " + u.path + (u.is_dir ? "/" : "") + (stick.exists(old) ? " (previous kept as " + old + ")" : ""));
  }
  res.ok = true;
  return res;
}

}  // namespace hakobu::ms

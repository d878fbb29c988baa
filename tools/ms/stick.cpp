#include "tools/ms/stick.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/statvfs.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>

namespace fs = std::filesystem;

extern char** environ;

namespace hakobu::ms {

int runProgram(const std::vector<std::string>& argv, std::string* output) {
  // posix_spawn rather than fork: cheap even from a big (or sanitised) process.
  int pipefd[2];
  if (::pipe2(pipefd, O_CLOEXEC) != 0) return -1;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipefd[1], 1);
  posix_spawn_file_actions_adddup2(&actions, pipefd[1], 2);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  // mtools: no geometry sanity check on image files.
  std::vector<std::string> env_store = {"MTOOLS_SKIP_CHECK=1"};
  for (char** e = environ; *e; ++e)
    if (std::strncmp(*e, "MTOOLS_SKIP_CHECK=", 18) != 0) env_store.push_back(*e);
  std::vector<char*> env;
  for (auto& e : env_store) env.push_back(e.data());
  env.push_back(nullptr);
  pid_t pid = -1;
  const int rc = ::posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), env.data());
  posix_spawn_file_actions_destroy(&actions);
  ::close(pipefd[1]);
  if (rc != 0) {
    ::close(pipefd[0]);
    return rc == ENOENT ? 127 : -1;
  }
  std::string out;
  char buf[4096];
  for (;;) {
    const ssize_t n = ::read(pipefd[0], buf, sizeof buf);
    if (n > 0) out.append(buf, static_cast<std::size_t>(n));
    else if (n < 0 && errno == EINTR) continue;
    else break;
  }
  ::close(pipefd[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (output) *output = out;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

namespace {

std::string firstLine(const std::string& s) {
  const std::size_t nl = s.find('\n');
  return nl == std::string::npos ? s : s.substr(0, nl);
}

class DirStick : public Stick {
 public:
  explicit DirStick(fs::path root) : root_(std::move(root)) {}
  std::string describe() const override { return root_.string(); }
  bool exists(const std::string& p) override {
    std::error_code ec;
    return fs::exists(root_ / p, ec);
  }
  bool isDir(const std::string& p) override {
    std::error_code ec;
    return fs::is_directory(root_ / p, ec);
  }
  bool mkdir(const std::string& p) override {
    std::error_code ec;
    if (fs::create_directory(root_ / p, ec) || fs::is_directory(root_ / p)) return syncDir(root_ / p);
    return fail("cannot create " + p + ": " + ec.message());
  }
  bool put(const std::string& local, const std::string& p) override {
    std::ifstream in(local, std::ios::binary);
    if (!in) return fail("cannot read " + local);
    const fs::path to = root_ / p;
    const int fd = ::open(to.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0) return fail("cannot write " + p + ": " + std::strerror(errno));
    char buf[65536];
    while (in) {
      in.read(buf, sizeof buf);
      std::size_t n = static_cast<std::size_t>(in.gcount()), off = 0;
      while (off < n) {
        const ssize_t w = ::write(fd, buf + off, n - off);
        if (w < 0 && errno == EINTR) continue;
        if (w <= 0) {
          ::close(fd);
          return fail("cannot write " + p + ": " + std::strerror(errno));
        }
        off += static_cast<std::size_t>(w);
      }
    }
    const bool ok = ::fsync(fd) == 0;
    ::close(fd);
    if (!ok) return fail("cannot flush " + p + " to the stick: " + std::strerror(errno));
    return syncDir(to.parent_path());
  }
  bool get(const std::string& p, const std::string& local) override {
    std::error_code ec;
    fs::copy_file(root_ / p, local, fs::copy_options::overwrite_existing, ec);
    return ec ? fail("cannot read back " + p + ": " + ec.message()) : true;
  }
  bool rename(const std::string& from, const std::string& to) override {
    std::error_code ec;
    fs::rename(root_ / from, root_ / to, ec);
    if (ec) return fail("cannot rename " + from + " to " + to + ": " + ec.message());
    return syncDir((root_ / to).parent_path());
  }
  bool removeTree(const std::string& p) override {
    std::error_code ec;
    fs::remove_all(root_ / p, ec);
    if (ec) return fail("cannot remove " + p + ": " + ec.message());
    return syncDir((root_ / p).parent_path());
  }
  std::uint64_t freeBytes() override {
    struct statvfs s{};
    if (::statvfs(root_.c_str(), &s) != 0) return 0;
    return static_cast<std::uint64_t>(s.f_bavail) * s.f_frsize;
  }
  std::uint32_t clusterBytes() override {
    struct statvfs s{};
    if (::statvfs(root_.c_str(), &s) != 0 || s.f_bsize == 0) return 16384;
    return static_cast<std::uint32_t>(s.f_bsize);
  }
  std::uint64_t capacityBytes() override {
    struct statvfs s{};
    if (::statvfs(root_.c_str(), &s) != 0) return 0;
    return static_cast<std::uint64_t>(s.f_blocks) * s.f_frsize;
  }
  std::uint64_t treeBytes(const std::string& p) override {
    const std::uint32_t c = clusterBytes();
    std::error_code ec;
    std::uint64_t n = 0;
    if (fs::is_regular_file(root_ / p, ec)) return (fs::file_size(root_ / p, ec) + c - 1) / c * c;
    if (!fs::is_directory(root_ / p, ec)) return 0;
    n += c;
    for (auto it = fs::recursive_directory_iterator(root_ / p, ec); !ec && it != fs::recursive_directory_iterator();
         it.increment(ec))
      n += it->is_directory(ec) ? c : (it->file_size(ec) + c - 1) / c * c;
    return n;
  }
  bool extract(const std::string& dir) override {
    std::error_code ec;
    fs::copy(root_, dir, fs::copy_options::recursive | fs::copy_options::overwrite_existing, ec);
    return ec ? fail("cannot copy " + root_.string() + ": " + ec.message()) : true;
  }

 private:
  bool fail(const std::string& m) {
    error_ = m;
    return false;
  }
  bool syncDir(const fs::path& d) {
    const int fd = ::open(d.c_str(), O_RDONLY | O_DIRECTORY);
    if (fd < 0) return true;
    ::fsync(fd);
    ::close(fd);
    return true;
  }
  fs::path root_;
};

class ImageStick : public Stick {
 public:
  explicit ImageStick(std::string image) : image_(std::move(image)) {}
  std::string describe() const override { return image_; }
  bool exists(const std::string& p) override { return listing().count(p) || listing().count(p + "/"); }
  bool isDir(const std::string& p) override { return p.empty() || listing().count(p + "/"); }
  bool mkdir(const std::string& p) override {
    if (isDir(p)) return true;
    return mtool({"mmd", "-i", image_, "::/" + p}, "create " + p);
  }
  bool put(const std::string& local, const std::string& p) override {
    return mtool({"mcopy", "-o", "-i", image_, local, "::/" + p}, "write " + p);
  }
  bool get(const std::string& p, const std::string& local) override {
    return run({"mcopy", "-n", "-o", "-i", image_, "::/" + p, local}, "read back " + p, false);
  }
  bool rename(const std::string& from, const std::string& to) override {
    const std::size_t slash = to.rfind('/');
    return mtool({"mren", "-i", image_, "::/" + from, slash == std::string::npos ? to : to.substr(slash + 1)},
                 "rename " + from + " to " + to);
  }
  bool removeTree(const std::string& p) override {
    if (!exists(p)) return true;
    return mtool({isDir(p) ? "mdeltree" : "mdel", "-i", image_, "::/" + p}, "remove " + p);
  }
  std::uint64_t freeBytes() override {
    std::string out;
    if (runProgram({"mdir", "-i", image_, "::/"}, &out) != 0) return 0;
    const std::size_t at = out.rfind("bytes free");
    if (at == std::string::npos) return 0;
    std::size_t b = out.rfind('\n', at);
    b = b == std::string::npos ? 0 : b + 1;
    std::uint64_t v = 0;
    for (std::size_t i = b; i < at; ++i)
      if (out[i] >= '0' && out[i] <= '9') v = v * 10 + static_cast<std::uint64_t>(out[i] - '0');
    return v;
  }
  std::uint32_t clusterBytes() override {
    std::string out;
    if (runProgram({"minfo", "-i", image_, "::"}, &out) != 0) return 16384;
    const std::size_t at = out.find("cluster size:");
    if (at == std::string::npos) return 16384;
    return static_cast<std::uint32_t>(std::strtoul(out.c_str() + at + 13, nullptr, 10)) * 512u;
  }
  std::uint64_t capacityBytes() override {
    std::error_code ec;
    return fs::file_size(image_, ec);
  }
  std::uint64_t treeBytes(const std::string& p) override {
    if (!exists(p)) return 0;
    std::string out;
    if (runProgram({"mdu", "-s", "-i", image_, "::/" + p}, &out) != 0) return 0;
    const std::size_t sp = out.find_last_of(' ');
    return sp == std::string::npos ? 0 : std::strtoull(out.c_str() + sp + 1, nullptr, 10) * clusterBytes();
  }
  bool extract(const std::string& dir) override {
    if (listing().empty()) return true;   // a blank stick
    return run({"mcopy", "-s", "-n", "-i", image_, "::/*", dir + "/"}, "read " + image_, false);
  }

 private:
  bool run(const std::vector<std::string>& argv, const std::string& what, bool changes) {
    std::string out;
    if (changes) listed_ = false;
    const int rc = runProgram(argv, &out);
    if (rc == 0) return true;
    error_ = "cannot " + what + " in " + image_ + ": " + (rc == 127 ? "mtools not installed" : firstLine(out));
    return false;
  }
  bool mtool(const std::vector<std::string>& argv, const std::string& what) { return run(argv, what, true); }
  // Every path on the image ("OPEN-R/", "OPEN-R/MW/CONF/OBJECT.CFG"), cached
  // until the next change.
  const std::set<std::string>& listing() {
    if (listed_) return list_;
    list_.clear();
    std::string out;
    if (runProgram({"mdir", "-b", "-/", "-a", "-i", image_, "::/"}, &out) == 0) {
      std::size_t pos = 0;
      while (pos < out.size()) {
        std::size_t nl = out.find('\n', pos);
        if (nl == std::string::npos) nl = out.size();
        std::string l = out.substr(pos, nl - pos);
        pos = nl + 1;
        if (!l.empty() && l.back() == '\r') l.pop_back();
        if (l.rfind("::/", 0) == 0 && l.size() > 3) list_.insert(l.substr(3));
      }
    }
    listed_ = true;
    return list_;
  }
  std::string image_;
  std::set<std::string> list_;
  bool listed_ = false;
};

}  // namespace

bool isImageFile(const std::string& target) {
  std::error_code ec;
  return fs::is_regular_file(target, ec);
}

std::unique_ptr<Stick> openStick(const std::string& target, std::string* error) {
  std::error_code ec;
  if (fs::is_directory(target, ec)) return std::make_unique<DirStick>(target);
  if (fs::is_regular_file(target, ec)) {
    std::string out;
    const int rc = runProgram({"minfo", "-i", target, "::"}, &out);
    if (rc == 127) {
      *error = target + ": mtools is not installed (tools/deps.sh installs it)";
      return nullptr;
    }
    if (rc != 0) {
      *error = target + ": not a FAT image (" + firstLine(out) + ")";
      return nullptr;
    }
    return std::make_unique<ImageStick>(target);
  }
  *error = target + ": no such folder or image file";
  return nullptr;
}

}  // namespace hakobu::ms

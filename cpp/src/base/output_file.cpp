#include "swarmc/base/output_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace swarmc {
namespace {

std::string directory_of(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

// The path a write lands on: a symlink's final target (which need not exist yet).
std::string resolved(std::string path) {
  struct stat st;
  for (int hop = 0; hop < 40 && lstat(path.c_str(), &st) == 0 && S_ISLNK(st.st_mode); ++hop) {
    char buf[PATH_MAX];
    const ssize_t len = readlink(path.c_str(), buf, sizeof buf - 1);
    if (len <= 0) break;
    const std::string link(buf, static_cast<std::size_t>(len));
    path = link.front() == '/' ? link : directory_of(path) + "/" + link;
  }
  return path;
}

bool is_special_file(const std::string& path) {
  struct stat st;
  return stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode);
}

}  // namespace

void check_output_path(const std::string& key, const std::string& path) {
  auto refuse = [&](const std::string& why) { throw std::invalid_argument(key + " = " + path + ": " + why); };
  if (path.empty()) refuse("an empty path");
  if (path.find('\0') != std::string::npos) refuse("the path contains a NUL byte");
  struct stat st;
  if (stat(path.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) refuse("is a directory");
    if (!S_ISREG(st.st_mode)) return;  // a device or a pipe: streamed to
  }
  const std::string dir = directory_of(resolved(path));
  if (stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) refuse("no such directory " + dir);
  if (access(dir.c_str(), W_OK) != 0) refuse("the directory " + dir + " is not writable");
  // The write's first step, tried: a new file beside the target. access()
  // passes where it cannot succeed (a virtual file system such as /proc, for root).
  static std::atomic<unsigned> probes{0};
  const std::string probe = dir + "/.swarmc-probe." + std::to_string(getpid()) + "." + std::to_string(probes++);
  const int fd = open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0600);
  if (fd < 0 && errno != EEXIST) refuse("cannot create a file in " + dir + " (" + std::strerror(errno) + ")");
  if (fd >= 0) {
    close(fd);
    std::remove(probe.c_str());
  }
}

void write_file_atomically(const std::string& path, const std::string& what,
                           const std::function<void(std::ostream&)>& write) {
  if (is_special_file(path)) {
    std::ofstream out(path, std::ios::binary);
    if (!out) throw std::runtime_error(path + ": cannot write the " + what + " file");
    write(out);
    out.flush();
    if (!out) throw std::runtime_error(path + ": writing the " + what + " file failed");
    return;
  }
  const std::string target = resolved(path);
  // A unique temporary beside the target, created with the mode a new file
  // gets (0666 less the umask, applied by the kernel: no process-wide umask
  // change), or the existing target's mode.
  struct stat existing;
  const mode_t mode = stat(target.c_str(), &existing) == 0 ? (existing.st_mode & 07777) : 0666;
  static std::atomic<unsigned> serial{0};
  std::string tmp;
  int fd = -1;
  for (int attempt = 0; fd < 0 && attempt < 100; ++attempt) {
    tmp = target + ".tmp." + std::to_string(getpid()) + "." + std::to_string(serial++);
    fd = open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL, mode);
    if (fd < 0 && errno != EEXIST) break;
  }
  if (fd < 0) throw std::runtime_error(path + ": cannot write the " + what + " file (" + std::strerror(errno) + ")");
  if (mode != 0666) fchmod(fd, mode);  // keep the existing file's permissions exactly
  close(fd);
  auto discard = [&] { std::remove(tmp.c_str()); };
  try {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(path + ": cannot write the " + what + " file");
    write(out);
    out.flush();
    if (!out) throw std::runtime_error(path + ": writing the " + what + " file failed");
  } catch (...) {
    discard();
    throw;
  }
  if (std::rename(tmp.c_str(), target.c_str()) != 0) {
    discard();
    throw std::runtime_error(path + ": cannot write the " + what + " file");
  }
}

}  // namespace swarmc

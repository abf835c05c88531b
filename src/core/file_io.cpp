#include "core/file_io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "core/diagnostics.h"

namespace dzbrief {

namespace fs = std::filesystem;

bool readTextFile(const std::string& path, std::string& out, std::string& error, size_t max_bytes) {
  // O_NONBLOCK: opening a FIFO must not wait for a writer; the type is then
  // checked on the open descriptor itself, so nothing can swap the file in between.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    error = path + ": cannot read: " + std::strerror(errno);
    return false;
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st;
  if (::fstat(fd, &st) != 0) {
    error = path + ": cannot read: " + std::strerror(errno);
    return false;
  }
  if (S_ISDIR(st.st_mode)) {
    error = path + ": is a directory, not a file";
    return false;
  }
  if (!S_ISREG(st.st_mode)) {
    error = path + ": is not a regular file (a device, FIFO or socket): give a file saved on disk";
    return false;
  }
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags >= 0) ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
  // The size is capped while reading: a reported size can be wrong (procfs, a growing file).
  out.clear();
  char buf[1 << 16];
  while (true) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      error = path + ": read error: " + std::strerror(errno);
      return false;
    }
    if (n == 0) break;
    if (out.size() + static_cast<size_t>(n) > max_bytes) {
      error = path + ": is too large (more than " + std::to_string(max_bytes >> 20) + " MiB)";
      out.clear();
      return false;
    }
    out.append(buf, static_cast<size_t>(n));
  }
  // Excel's "CSV UTF-8" and Notepad start a file with a UTF-8 byte-order
  // mark; it is not part of the text (a header's first column would not match).
  if (out.rfind("\xEF\xBB\xBF", 0) == 0) out.erase(0, 3);
  return true;
}

AtomicFileSet::~AtomicFileSet() {
  for (const auto& p : pending_)
    if (!p.temp.empty()) std::remove(p.temp.c_str());
}

void AtomicFileSet::add(const std::string& path, std::string contents) {
  pending_.push_back({path, std::move(contents), {}});
}

void AtomicFileSet::commit() {
  for (auto& p : pending_) {
    fs::path target(p.path);
    std::string temp = (target.parent_path() / ("." + target.filename().string() + ".tmp." + std::to_string(::getpid()))).string();
    FILE* f = std::fopen(temp.c_str(), "wb");
    if (!f) throw EnvironmentError(p.path + ": cannot write: " + std::strerror(errno));
    p.temp = temp;
    bool ok = std::fwrite(p.contents.data(), 1, p.contents.size(), f) == p.contents.size();
    ok = (std::fflush(f) == 0) && ok;
    ok = (::fsync(fileno(f)) == 0) && ok;
    ok = (std::fclose(f) == 0) && ok;
    if (!ok) throw EnvironmentError(p.path + ": write failed: " + std::strerror(errno));
  }
  for (auto& p : pending_) {
    if (std::rename(p.temp.c_str(), p.path.c_str()) != 0)
      throw EnvironmentError(p.path + ": cannot rename into place: " + std::strerror(errno));
    p.temp.clear();
  }
  pending_.clear();
}

TemporaryFolder::TemporaryFolder(const std::string& prefix) {
  std::string pattern = (std::filesystem::temp_directory_path() / (prefix + "-XXXXXX")).string();
  if (!::mkdtemp(pattern.data())) throw EnvironmentError("cannot make a temporary folder " + pattern);
  path_ = pattern;
}

TemporaryFolder::~TemporaryFolder() {
  std::error_code ignored;  // a folder already gone is no reason to fail
  std::filesystem::remove_all(path_, ignored);
}

}  // namespace dzbrief
